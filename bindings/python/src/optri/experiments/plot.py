"""The figures: errors against sigma (the paper's Fig. 6 and 8) and the three
images of each scene (Fig. 5 and 7)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")  # files only: no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .scenes import IMAGE_SIZE, Scene  # noqa: E402


def errors_figure(scene: Scene, rows: list, path) -> None:
    """Top: (a) mean reprojection error and (b) RMS 3-D error against sigma,
    as in the paper.  Bottom: the same divided by their ideal values (3 sigma^2
    and the KCR bound), where the gap between the methods is easier to read."""
    def col(method, name):
        sel = [r for r in rows if r.scene == scene.name and r.method == method]
        return np.array([r.sigma_px for r in sel]), np.array([getattr(r, name) for r in sel])

    styles = {"optimal": ("o-", "C0", "optimal (optri)"),
              "linear": ("s--", "C3", "linear (eq. 40, = cv2)")}
    fig, axes = plt.subplots(2, 2, figsize=(9.0, 6.4), dpi=80, sharex=True)
    (ax1, ax2), (ax3, ax4) = axes
    s, theory = col("optimal", "theory_err_px2")
    _, kcr = col("optimal", "kcr_rms_3d")
    for m, (fmt, color, label) in styles.items():
        s, e = col(m, "mean_err_px2")
        ax1.plot(s, e, fmt, color=color, label=label)
        ax3.plot(s, e / theory, fmt, color=color, label=label)
        s, r = col(m, "rms_3d")
        ax2.plot(s, r, fmt, color=color, label=label)
        ax4.plot(s, r / kcr, fmt, color=color, label=label)
    ax1.plot(s, theory, ":", color="k", label=r"theory $3\sigma^2$")
    ax2.plot(s, kcr, ":", color="k", label="KCR lower bound")
    ax3.axhline(1.0, ls=":", color="k")
    ax4.axhline(1.0, ls=":", color="k")
    ax1.set_ylabel(r"mean reprojection error (px$^2$)")
    ax1.set_title("(a) reprojection error")
    ax2.set_ylabel("RMS 3-D error (world units)")
    ax2.set_title("(b) 3-D error")
    ax3.set_ylabel(r"reprojection error / $3\sigma^2$")
    ax4.set_ylabel("RMS 3-D error / KCR bound")
    for ax in (ax1, ax2):
        ax.set_ylim(bottom=0)
    for ax in axes.ravel():
        ax.set_xlim(0, max(s) * 1.05)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    for ax in (ax3, ax4):
        ax.set_xlabel(r"$\sigma$ (px)")
    fig.suptitle(f"{scene.title}: {rows[0].trials} trials per sigma, {rows[0].points} points",
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def views_figure(scene: Scene, path) -> None:
    """The noise-free images of the grid in every view, grid lines drawn."""
    x = scene.project()
    side = int(round(np.sqrt(x.shape[1])))
    fig, axes = plt.subplots(1, len(x), figsize=(3.0 * len(x), 3.2), dpi=80)
    for k, ax in enumerate(axes):
        g = x[k].reshape(side, side, 2)
        for line in list(g) + list(g.transpose(1, 0, 2)):
            ax.plot(line[:, 0], line[:, 1], "-", color="0.6", lw=0.6)
        ax.plot(x[k][:, 0], x[k][:, 1], ".", color="C0", ms=3)
        ax.set_xlim(0, IMAGE_SIZE[0])
        ax.set_ylim(IMAGE_SIZE[1], 0)  # image y points down
        ax.set_aspect("equal")
        ax.set_title(f"view {k}", fontsize=9)
        ax.tick_params(labelsize=7)
    fig.suptitle(f"{scene.title}: the three 1000x1000 images", fontsize=10)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
