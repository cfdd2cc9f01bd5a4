"""gtsam_bench.py -- optri's N-view optimum against GTSAM's triangulatePoint3.

GTSAM (PyPI ``gtsam``) is the strongest nonlinear peer a user would pick:
``triangulatePoint3(cameras, measurements, rank_tol, optimize=True)`` runs
Levenberg-Marquardt on X from the DLT.  On the same noisy points (sigma 1 px)
this measures, for each view count and two geometries (cameras around the
points, and forward motion: centres on one line, points within a degree of
it):

- time per point: GTSAM one point per call (it has no batch form), optri one
  point per call from Python (the same call overhead: a rig made anew each
  call, as GTSAM's camera set is read anew), and optri's batch call (the way
  the library is meant to be used); medians of interleaved repetitions;
- how often each reaches the minimum.  The reference minimum of a point is
  the smallest reprojection error of an independent numpy
  Levenberg-Marquardt (tests/python/scenegen.py) started from every
  answer, the true point, the DLT and the DLT of consecutive pairs of views
  -- a multi-start polish that does not trust either method.  A point
  counts as reached when its error is within 1e-9 relative of that
  (GTSAM's default tolerances stop earlier, so 1e-6 too).  For optri also:
  how many results are OPTRI_OK, and how many of those are not at the
  minimum (a wrong ``ok``; must be 0);
- what GTSAM throws (it raises when its point is behind a camera).

Usage:  build/venv/bin/python tests/bench/gtsam_bench.py [--points N] [--reps R]
        [--views 3,4,6,10,16]
(``make bench`` installs gtsam into the venv, tests/bench/requirements.txt,
and runs it.)
"""

from __future__ import annotations

import argparse
import collections
import importlib.metadata
import os
import statistics
import sys
import time

import numpy as np

import optri

# The tests' numpy geometry (independent of optri): projection, error, DLT
# and a batch Levenberg-Marquardt on X.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "python"))
from scenegen import dlt, levenberg_marquardt, project, reprojection_error  # noqa: E402

try:
    import gtsam
except ImportError:  # pragma: no cover - the Makefile installs it
    sys.exit("gtsam_bench: gtsam is missing (pip install -r tests/bench/requirements.txt)")


def look_at(C, target, f=800.0, cx=512.0, cy=384.0):
    """K, R (world to camera) and P = K [R | -R C] of a camera at C looking at target."""
    z = np.asarray(target, float) - C
    z /= np.linalg.norm(z)
    x = np.cross((0.0, -1.0, 0.0), z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    R = np.vstack([x, y, z])
    K = np.array([[f, 0.0, cx], [0.0, f, cy], [0.0, 0.0, 1.0]])
    return K, R, C, K @ np.hstack([R, -(R @ C)[:, None]])


def general_rig(n):
    """n cameras 5.5 .. 6.5 away around the unit cube (tests/bench ring_points)."""
    cams = []
    for k in range(n):
        a, e = 1.1 * np.sin(2.4 * k + 0.6), 0.35 * np.cos(3.1 * k)
        d = 5.5 + 0.5 * (1.0 + np.sin(1.7 * k))
        C = np.array([d * np.sin(a) * np.cos(e), d * np.sin(e), -d * np.cos(a) * np.cos(e)])
        cams.append(look_at(C, (0.1 * np.sin(k), 0.1 * np.cos(2.0 * k), 0.0)))
    return cams


def forward_rig(n):
    """Forward motion (tests/bench forward_points): centres 0.5 apart on the z
    axis, each looking along it within 1.3 degrees."""
    cams = []
    for k in range(n):
        C = np.array([0.0, 0.0, -0.5 * k])
        tilt = np.array([0.2 * np.sin(1.3 * k), 0.2 * np.cos(2.1 * k), 0.0])
        cams.append(look_at(C, C + np.array([0.0, 0.0, 10.0]) + tilt))
    return cams


def points(kind, n, rng):
    if kind == "general":
        return rng.uniform(-1.0, 1.0, (n, 3))
    # forward motion: 5 .. 15 ahead, within 1 degree of the line of centres
    z = rng.uniform(5.0, 15.0, n)
    ang = np.radians(rng.uniform(0.0, 1.0, n))
    phi = rng.uniform(0.0, 2 * np.pi, n)
    return np.stack([z * np.tan(ang) * np.cos(phi), z * np.tan(ang) * np.sin(phi), z], axis=1)


def gtsam_cameras(cams):
    out = gtsam.CameraSetCal3_S2()
    for K, R, C, _ in cams:
        pose = gtsam.Pose3(gtsam.Rot3(R.T), gtsam.Point3(*C))
        cal = gtsam.Cal3_S2(K[0, 0], K[1, 1], K[0, 1], K[0, 2], K[1, 2])
        out.append(gtsam.PinholeCameraCal3_S2(pose, cal))
    return out


def kind_of(e):
    """What GTSAM threw: its cheirality exception arrives as a RuntimeError
    whose message names it."""
    return "cheirality" if "Cheirality" in str(e) else type(e).__name__


def run_gtsam(gcams, meas):
    """GTSAM on every point; NaN rows where it throws, and the throws by kind."""
    X = np.full((len(meas), 3), np.nan)
    thrown = collections.Counter()
    for i, m in enumerate(meas):
        try:
            X[i] = gtsam.triangulatePoint3(gcams, m, 1e-9, True)
        except Exception as e:  # noqa: BLE001 - counted and reported by kind
            thrown[kind_of(e)] += 1
    return X, thrown


def run_gtsam_tight(gcams, meas):
    """GTSAM's own Levenberg-Marquardt with tight tolerances (relative and
    absolute 1e-15, 1000 iterations) on the graph triangulatePoint3 builds,
    from the same DLT start; the graph is built in Python, so its time says
    little.  NaN rows where it throws."""
    X = np.full((len(meas), 3), np.nan)
    thrown = collections.Counter()
    model = gtsam.noiseModel.Unit.Create(2)
    params = gtsam.LevenbergMarquardtParams()
    params.setRelativeErrorTol(1e-15)
    params.setAbsoluteErrorTol(1e-15)
    params.setMaxIterations(1000)
    for i, m in enumerate(meas):
        try:
            X0 = gtsam.triangulatePoint3(gcams, m, 1e-9, False)
            graph = gtsam.NonlinearFactorGraph()
            for k in range(len(m)):
                graph.add(gtsam.TriangulationFactorCal3_S2(gcams[k], m[k], model, 0))
            values = gtsam.Values()
            values.insert(0, X0)
            X[i] = gtsam.LevenbergMarquardtOptimizer(graph, values, params).optimize().atPoint3(0)
        except Exception as e:  # noqa: BLE001 - counted and reported by kind
            thrown[kind_of(e)] += 1
    return X, thrown


def run_optri_loop(Ps, per_point):
    X = np.empty((len(per_point), 3))
    for i, xs in enumerate(per_point):
        X[i] = optri.triangulate(Ps, xs).points[0]
    return X


def errors(Ps, xs, X):
    """Reprojection errors, inf where X is not finite."""
    ok = np.isfinite(X).all(axis=1)
    E = np.full(len(X), np.inf)
    if ok.any():
        with np.errstate(all="ignore"):
            E[ok] = reprojection_error(Ps, [x[ok] for x in xs], X[ok])
    return np.where(np.isfinite(E), E, np.inf)


def reference_minimum(Ps, xs, starts):
    """The smallest error of the numpy LM from each start (and of the starts)."""
    best = np.full(len(xs[0]), np.inf)
    for S in starts:
        ok = np.isfinite(S).all(axis=1)
        S = np.where(ok[:, None], S, 0.0)
        best = np.minimum(best, np.where(ok, errors(Ps, xs, S), np.inf))
        best = np.minimum(best, errors(Ps, xs, levenberg_marquardt(Ps, xs, S, iterations=100)))
    return best


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--points", type=int, default=2000, help="points per case (default 2000)")
    ap.add_argument("--reps", type=int, default=3, help="interleaved repetitions (default 3)")
    ap.add_argument("--views", default="3,4,6,10,16", help="view counts (default 3,4,6,10,16)")
    a = ap.parse_args()
    if a.points < 1 or a.reps < 1:
        ap.error("--points and --reps must be at least 1")
    views = [int(s) for s in a.views.split(",")]
    if any(v < 2 or v > optri.MAX_VIEWS for v in views):
        ap.error(f"--views: each count must be 2 .. {optri.MAX_VIEWS}")
    rng = np.random.default_rng(20240915)
    print(f"# GTSAM {importlib.metadata.version('gtsam')} (PyPI) against optri "
          f"{optri.__version__}: {a.points} points per case, sigma 1 px, {a.reps} interleaved "
          f"repetitions, one thread; load average {os.getloadavg()[0]:.2f} at start\n")
    print("Times in µs per point (median over repetitions).  'at the minimum': within 1e-9 "
          "relative of the\nmulti-start reference (GTSAM also within 1e-6).\n")
    print("Tight GTSAM: its Levenberg-Marquardt with tolerances 1e-15 and 1000 iterations from "
          "the same DLT\n(graphs built in Python, so its time is not comparable).  Throws: "
          "default / tight.  optri ok (of\nwhich behind every camera: through infinity, "
          "cheirality by agreement, lib/doc/math.md).\n")
    print("| geometry | views | GTSAM (per call) | optri (per call) | optri (batch) | "
          "GTSAM / optri per call | GTSAM at the minimum, 1e-9 / 1e-6 | GTSAM worst gap | "
          "tight GTSAM at the minimum | GTSAM throws | optri ok | optri ok, not at the minimum | "
          "optri flagged, at the minimum anyway |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|---:|---:|")
    for kind in ("general", "forward"):
        for v in views:
            cams = general_rig(v) if kind == "general" else forward_rig(v)
            Ps = [c[3] for c in cams]
            X0 = points(kind, a.points, rng)
            xs = [project(P, X0) + rng.normal(0.0, 1.0, (a.points, 2)) for P in Ps]
            gcams = gtsam_cameras(cams)
            # Inputs in each contender's own form, made before the clock runs.
            meas = [[np.array([x[i, 0], x[i, 1]]) for x in xs] for i in range(a.points)]
            per_point = [[x[i:i + 1] for x in xs] for i in range(a.points)]
            t = {"gtsam": [], "loop": [], "batch": [], "tight": []}
            for _ in range(a.reps):
                s = time.perf_counter()
                Xg, thrown = run_gtsam(gcams, meas)
                t["gtsam"].append(time.perf_counter() - s)
                s = time.perf_counter()
                run_optri_loop(Ps, per_point)
                t["loop"].append(time.perf_counter() - s)
                s = time.perf_counter()
                res = optri.triangulate(Ps, xs)
                t["batch"].append(time.perf_counter() - s)
                s = time.perf_counter()
                Xt, thrown_t = run_gtsam_tight(gcams, meas)
                t["tight"].append(time.perf_counter() - s)
            us = {k: 1e6 * statistics.median(v_) / a.points for k, v_ in t.items()}

            Eo = errors(Ps, xs, res.points)
            Eg = errors(Ps, xs, Xg)
            Et = errors(Ps, xs, Xt)
            starts = [res.points, Xg, Xt, X0, dlt(Ps, xs)]
            starts += [dlt(Ps[k:k + 2], xs[k:k + 2]) for k in range(v - 1)]
            best = np.minimum(reference_minimum(Ps, xs, starts), np.minimum(Eo, Eg))
            best = np.minimum(best, Et)
            ran = np.isfinite(Eg)
            gap = (Eg[ran] - best[ran]) / best[ran]
            g9 = int(np.sum(Eg <= best * (1 + 1e-9) + 1e-12))
            g6 = int(np.sum(Eg <= best * (1 + 1e-6) + 1e-12))
            at_min = Eo <= best * (1 + 1e-9) + 1e-12
            t9 = int(np.sum(Et <= best * (1 + 1e-9) + 1e-12))
            ok = res.status == optri.Status.OK
            # A point through infinity: in front of no camera (optri's
            # cheirality rule counts agreement, see lib/doc/math.md).
            depth = np.stack([(res.points - c[2]) @ c[1][2] for c in cams], axis=1)
            behind_all = int(np.sum(ok & (depth < 0).all(axis=1)))

            def names(c):
                return ", ".join(f"{n} {k}" for n, k in sorted(c.items())) or "0"

            throws = f"{names(thrown)} / {names(thrown_t)}"
            print(f"| {kind} | {v} | {us['gtsam']:.2f} | {us['loop']:.2f} | {us['batch']:.2f} | "
                  f"{us['gtsam'] / us['loop']:.2f} | {g9} / {g6} of {a.points} | "
                  f"{gap.max() if gap.size else float('nan'):.1e} | {t9} ({us['tight']:.0f} µs) | "
                  f"{throws} | {int(ok.sum())} ({behind_all}) | {int(np.sum(ok & ~at_min))} | "
                  f"{int(np.sum(~ok & at_min))} of {int(np.sum(~ok))} |")
            sys.stdout.flush()
    print(f"\nload average {os.getloadavg()[0]:.2f} at the end")


if __name__ == "__main__":
    main()
