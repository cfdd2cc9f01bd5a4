"""The paper's section-10 experiments, rerun with optri.

``python -m optri.experiments`` (see ``__main__.py``) runs them from the
command line.  For each scene of ``scenes.py`` and each noise level sigma,
Gaussian noise of standard deviation sigma pixels is added to the x and y of
every image point, independently, ``trials`` times; every noisy point set is
triangulated by the optimal method and by the linear one (eq. 40 on the raw
data), and we record

- the mean reprojection error E = sum_k ||x_k - proj_k(X)||^2 (px^2) over
  points and trials, against its first-order expectation (2V - 3) sigma^2
  = 3 sigma^2 for three views (f0^2 E / sigma^2 is chi-square with 3 degrees
  of freedom for the maximum-likelihood estimate);
- the RMS 3-D error sqrt(mean ||X - X_true||^2), against the KCR lower
  bound sigma sqrt(mean trace (sum_k A_k^T A_k)^-1), A_k the 2x3 Jacobian of
  the projection into view k at the true point.

Both errors are computed here from the returned 3-D points, independently
of the core's own err_px2.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from .. import triangulate
from .progress import Progress
from .scenes import SCENES, Scene, project

SIGMAS = (0.5, 1.0, 1.5, 2.0, 2.5, 3.0)
METHODS = ("optimal", "linear")

#: Points per call into the core: a few hundred trials at a time keeps the
#: progress bar moving without making the Python overhead visible.
BATCH_POINTS = 20000


@dataclass
class Row:
    """One line of results.csv."""

    scene: str
    sigma_px: float
    method: str
    trials: int
    points: int
    mean_err_px2: float
    theory_err_px2: float
    rms_3d: float
    kcr_rms_3d: float
    mean_iterations: float
    not_ok: int


def reprojection_error(Ps: np.ndarray, x: np.ndarray, X: np.ndarray) -> np.ndarray:
    """(M,) sum over views of ||x_k - proj_k(X)||^2; x (V, M, 2), X (M, 3)."""
    return sum(((x[k] - project(P, X)) ** 2).sum(axis=1) for k, P in enumerate(Ps))


def kcr_mean_square(scene: Scene) -> float:
    """mean_i trace((sum_k A_k^T A_k)^-1) at the true points: the KCR bound on
    the mean square 3-D error per unit sigma^2."""
    Xh = np.hstack([scene.X, np.ones((len(scene.X), 1))])
    H = np.zeros((len(scene.X), 3, 3))
    for P in scene.Ps:
        p = Xh @ P.T  # (N, 3) homogeneous image points
        w = p[:, 2:3]
        # d(p_r / p_3)/dX = (P_r - (p_r / p_3) P_3)[:3] / p_3, for r = 1, 2
        A = np.stack(
            [(P[r, :3] - (p[:, r : r + 1] / w) * P[2, :3]) / w for r in (0, 1)], axis=1
        )
        H += np.einsum("nri,nrj->nij", A, A)
    return float(np.trace(np.linalg.inv(H), axis1=1, axis2=2).mean())


def run_scene(scene: Scene, sigmas, trials: int, seed: int, progress: bool = True) -> list:
    """All rows for one scene: for every sigma, `trials` noisy copies of the
    grid, each triangulated by both methods."""
    clean = scene.project()  # (V, N, 2)
    n_views, n_pts = clean.shape[0], clean.shape[1]
    kcr = kcr_mean_square(scene)
    per_batch = max(1, BATCH_POINTS // n_pts)
    bar = Progress(len(sigmas) * trials, f"{scene.name:>7}", enabled=progress)
    rows = []
    for si, sigma in enumerate(sigmas):
        # One stream per (scene, sigma): a row does not depend on which other
        # sigmas were run.
        rng = np.random.default_rng([seed, list(SCENES).index(scene.name), si])
        acc = {m: dict(err=0.0, sq3d=0.0, iters=0.0, not_ok=0) for m in METHODS}
        done = 0
        while done < trials:
            t = min(per_batch, trials - done)
            noisy = np.tile(clean, (1, t, 1)) + rng.normal(0.0, sigma, (n_views, t * n_pts, 2))
            truth = np.tile(scene.X, (t, 1))
            for m in METHODS:
                res = triangulate(scene.Ps, noisy, method=m)
                a = acc[m]
                a["err"] += reprojection_error(scene.Ps, noisy, res.points).sum()
                a["sq3d"] += ((res.points - truth) ** 2).sum()
                a["iters"] += res.iterations.sum()
                a["not_ok"] += int((~res.ok).sum())
            done += t
            bar.update(t, f"sigma={sigma:g}")
        count = trials * n_pts
        for m in METHODS:
            a = acc[m]
            rows.append(
                Row(
                    scene=scene.name,
                    sigma_px=float(sigma),
                    method=m,
                    trials=trials,
                    points=n_pts,
                    mean_err_px2=a["err"] / count,
                    theory_err_px2=(2 * n_views - 3) * sigma**2,
                    rms_3d=float(np.sqrt(a["sq3d"] / count)),
                    kcr_rms_3d=float(sigma * np.sqrt(kcr)),
                    mean_iterations=a["iters"] / count,
                    not_ok=a["not_ok"],
                )
            )
    bar.close()
    return rows


def write_csv(rows: list, path) -> None:
    import csv

    fields = list(asdict(rows[0]))
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields)
        w.writeheader()
        for r in rows:
            d = asdict(r)
            w.writerow({k: (f"{v:.9g}" if isinstance(v, float) else v) for k, v in d.items()})


__all__ = ["Row", "SIGMAS", "SCENES", "run_scene", "write_csv", "kcr_mean_square"]
