"""How far the first-order covariance can be trusted, by triangulation angle
and view count: a Monte Carlo table (issue 21, point 4).

For each N and angle: N cameras (f = 600 px, 1000 x 1000 images) with their
centres evenly spaced on a line across the viewing direction, at range 5 from
the true point, the outermost two seeing it at the given angle; every camera
looks at the point.  Draws of sigma = 1 px noise on every view; each draw
triangulated by optri.triangulate (sigma given: the covariance is the KCR
bound at the returned point).  Printed per cell:

  - trace ratio: trace of the true spread E[(X - X_true)(X - X_true)^T] over
    the draws, divided by the trace of the KCR bound at the true point
    (computed here with numpy, independently of optri); 1 when the
    first-order covariance is right;
  - outside 95 %: the share of draws whose (X - X_true)^T V^-1 (X - X_true),
    with optri's own V at the returned point, is above the chi-squared(3)
    95 % point 7.815 (5 % when V is right);
  - behind: draws behind every camera (pushed through infinity by the noise);
  - not ok: draws whose status is not ok.

Then, with sigma estimated from each point's own residual, the statistics of
(X - X_true)^T V^-1 (X - X_true) by N: 3 F(3, 2N - 3), whose mean is
infinite for two views (issue 21, point 5).

    build/venv/bin/python tests/bench/angle_bench.py [--draws 4000] [--seed 21]
"""
import argparse

import numpy as np

import optri

CHI2_3_95 = 7.814727903251178
RANGE = 5.0
K = np.array([[600.0, 0, 500], [0, 600, 500], [0, 0, 1]])


def camera(C, target=(0.0, 0.0, 0.0)):
    z = np.asarray(target, float) - C
    z /= np.linalg.norm(z)
    x = np.cross((0.0, 1.0, 0.0), z)
    x /= np.linalg.norm(x)
    R = np.vstack([x, np.cross(z, x), z])
    return K @ np.hstack([R, -R @ C.reshape(3, 1)])


def rig(n, angle_deg):
    """n cameras on the line z = -RANGE, the outer two at +-b/2, b such that
    they see the origin at angle_deg."""
    b = 2.0 * RANGE * np.tan(np.radians(angle_deg) / 2.0)
    xs = np.linspace(-b / 2.0, b / 2.0, n)
    return [camera(np.array([x, 0.0, -RANGE])) for x in xs]


def kcr(Ps, X, sigma=1.0):
    H = np.zeros((3, 3))
    for P in Ps:
        p = P @ np.append(X, 1.0)
        u = p[:2] / p[2]
        A = (P[:2, :3] - np.outer(u, P[2, :3])) / p[2]
        H += A.T @ A
    return sigma**2 * np.linalg.inv(H)


def cell(n, angle, draws, rng):
    Ps = rig(n, angle)
    Xt = np.zeros(3)
    xs = []
    for P in Ps:
        p = P @ np.append(Xt, 1.0)
        xs.append(p[:2] / p[2] + rng.normal(0.0, 1.0, (draws, 2)))
    res = optri.triangulate(Ps, xs, covariance=True, sigma=1.0)
    e = res.points - Xt
    fin = np.isfinite(e).all(axis=1)
    spread = e[fin].T @ e[fin] / max(fin.sum(), 1)
    ratio = np.trace(spread) / np.trace(kcr(Ps, Xt))
    good = fin & np.isfinite(res.covariance).all(axis=(1, 2))
    q = np.full(draws, np.inf)
    q[good] = np.einsum("ni,nij,nj->n", e[good], np.linalg.inv(res.covariance[good]), e[good])
    outside = np.mean(q > CHI2_3_95)
    behind = np.mean(res.points[:, 2] < -RANGE)  # beyond the line of the centres
    not_ok = np.mean(res.status != optri.Status.OK)
    return ratio, outside, behind, not_ok, np.median(res.angle_deg)


def nees_estimated(n, draws, rng, angle=20.0):
    """(X - X_true)^T V^-1 (X - X_true) with sigma estimated from each point's
    residual (d = 2n - 3 degrees of freedom): 3 F(3, d), heavy-tailed for
    small d (mean infinite for d <= 2, that is n = 2)."""
    Ps = rig(n, angle)
    xs = []
    for P in Ps:
        p = P @ np.array([0.0, 0, 0, 1])
        xs.append(p[:2] / p[2] + rng.normal(0.0, 1.0, (draws, 2)))
    res = optri.triangulate(Ps, xs, covariance=True)
    e = res.points
    good = np.isfinite(res.covariance).all(axis=(1, 2))
    q = np.einsum("ni,nij,nj->n", e[good], np.linalg.inv(res.covariance[good]), e[good])
    return np.mean(q), np.median(q), np.mean(q > CHI2_3_95), np.max(q)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--draws", type=int, default=4000)
    ap.add_argument("--seed", type=int, default=21)
    ap.add_argument("--views", default="2,3,4,8")
    ap.add_argument("--angles", default="0.1,0.23,0.5,1,2,3,5,10,20")
    a = ap.parse_args()
    rng = np.random.default_rng(a.seed)
    print(f"sigma 1 px, f 600 px, range {RANGE}, {a.draws} draws a cell")
    print("| N | angle (deg) | median reported angle | trace ratio (spread / KCR) "
          "| outside 95 % | behind the centres | not ok |")
    print("|---:|---:|---:|---:|---:|---:|---:|")
    for n in (int(v) for v in a.views.split(",")):
        for ang in (float(v) for v in a.angles.split(",")):
            r, o, b, nk, med = cell(n, ang, a.draws, rng)
            print(f"| {n} | {ang:g} | {med:.3g} | {r:.3g} | {100 * o:.1f} % | "
                  f"{100 * b:.1f} % | {100 * nk:.1f} % |")
    print()
    print("sigma estimated from each point's residual (20 degrees, the same rig):")
    print("| N | d = 2N - 3 | mean NEES | 3d/(d-2) | median NEES | above chi2(3) 95 % | max |")
    print("|---:|---:|---:|---:|---:|---:|---:|")
    for n in (int(v) for v in a.views.split(",")):
        m, med, above, mx = nees_estimated(n, a.draws, rng)
        d = 2 * n - 3
        want = f"{3 * d / (d - 2):.3f}" if d > 2 else "infinite"
        print(f"| {n} | {d} | {m:.4g} | {want} | {med:.3f} | {100 * above:.1f} % | {mx:.3g} |")


if __name__ == "__main__":
    main()
