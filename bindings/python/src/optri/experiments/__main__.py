"""python -m optri.experiments: rerun the paper's section-10 experiments.

Writes, into --out: results.csv (every number plotted), <scene>.png (mean
reprojection error and RMS 3-D error against sigma, optimal vs linear, with
the theoretical 3 sigma^2 and the KCR bound) and <scene>-views.png (the three
images of the grid).  A progress bar over the trials goes to stderr.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

from . import SCENES, SIGMAS, run_scene, write_csv


def _sigmas(text: str) -> list:
    try:
        values = [float(s) for s in text.split(",") if s.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a comma-separated list of numbers: {text!r}")
    if not values or any(not v > 0 for v in values):
        raise argparse.ArgumentTypeError("sigmas must be positive numbers")
    return values


def _positive(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not an integer: {text!r}")
    if n < 1:
        raise argparse.ArgumentTypeError("must be at least 1")
    return n


def main(argv=None) -> int:
    p = argparse.ArgumentParser(
        prog="python -m optri.experiments",
        description="Rerun the experiments of section 10 of Sugaya, Niitsuma & Kanatani, "
        "'Optimal Triangulation from Three Views': a planar grid seen by three cameras "
        "with collinear centres, and a curved grid seen by three surrounding cameras "
        "(1000x1000 images, f = 600 px; geometry in optri/experiments/scenes.py).",
        formatter_class=argparse.ArgumentDefaultsHelpFormatter,
    )
    p.add_argument("--out", type=Path, default=Path("optri-experiments"),
                   help="output directory (created if needed)")
    p.add_argument("--trials", type=_positive, default=1000,
                   help="noisy trials per sigma (the paper's 1000; e.g. 20 for a quick run)")
    p.add_argument("--sigmas", type=_sigmas, default=list(SIGMAS),
                   help="comma-separated noise levels in pixels")
    p.add_argument("--scenes", default=",".join(SCENES),
                   help=f"comma-separated subset of: {', '.join(SCENES)}")
    p.add_argument("--seed", type=int, default=0, help="random seed")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    args = p.parse_args(argv)

    names = [s.strip() for s in args.scenes.split(",") if s.strip()]
    unknown = [s for s in names if s not in SCENES]
    if unknown or not names:
        p.error(f"unknown scene(s) {unknown}; choose from {', '.join(SCENES)}")
    try:
        from . import plot
    except ImportError as e:
        print(f"optri.experiments needs matplotlib for the figures ({e}); "
              "pip install 'optri[experiments]'", file=sys.stderr)
        return 2

    args.out.mkdir(parents=True, exist_ok=True)
    t0 = time.monotonic()
    rows, written = [], []
    for name in names:
        scene = SCENES[name]()
        scene_rows = run_scene(scene, args.sigmas, args.trials, args.seed,
                               progress=not args.quiet)
        rows += scene_rows
        for path, draw in ((args.out / f"{name}.png", plot.errors_figure),
                           (args.out / f"{name}-views.png", None)):
            if draw is None:
                plot.views_figure(scene, path)
            else:
                draw(scene, scene_rows, path)
            written.append(path)
    csv_path = args.out / "results.csv"
    write_csv(rows, csv_path)
    written.append(csv_path)

    print(f"{'scene':<8} {'sigma':>5} {'method':<8} {'mean E px^2':>12} {'3 sigma^2':>10} "
          f"{'RMS 3-D':>10} {'KCR':>10} {'iters':>6} {'not ok':>6}")
    for r in rows:
        print(f"{r.scene:<8} {r.sigma_px:5.2f} {r.method:<8} {r.mean_err_px2:12.4f} "
              f"{r.theory_err_px2:10.4f} {r.rms_3d:10.5f} {r.kcr_rms_3d:10.5f} "
              f"{r.mean_iterations:6.2f} {r.not_ok:6d}")
    print(f"{args.trials} trials per sigma in {time.monotonic() - t0:.1f} s; wrote:")
    for path in written:
        print(f"  {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
