"""Synthetic cameras and points for the optri tests, built with numpy alone
(nothing here calls optri, so the tests compare optri with independent
arithmetic and with OpenCV)."""

from __future__ import annotations

import numpy as np

K = np.array([[600.0, 0.0, 500.0], [0.0, 600.0, 500.0], [0.0, 0.0, 1.0]])


def rotation(axis_angle) -> np.ndarray:
    """Rodrigues' formula."""
    w = np.asarray(axis_angle, dtype=float)
    th = np.linalg.norm(w)
    if th == 0:
        return np.eye(3)
    k = w / th
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(th) * kx + (1 - np.cos(th)) * kx @ kx


def camera(R, C, Kmat=K) -> np.ndarray:
    """P = K [R | -R C]: a camera at centre C with world-to-camera rotation R."""
    C = np.asarray(C, dtype=float)
    return Kmat @ np.hstack([R, -(R @ C)[:, None]])


def project(P, X) -> np.ndarray:
    """(N, 2) pixel projections of X (N, 3)."""
    x = X @ P[:, :3].T + P[:, 3]
    return x[:, :2] / x[:, 2:3]


def reprojection_error(Ps, xs, X) -> np.ndarray:
    """(N,) sum over views of ||x_k - proj_k(X)||^2."""
    return sum(((x - project(P, X)) ** 2).sum(axis=1) for P, x in zip(Ps, xs))


def centre(P) -> np.ndarray:
    """Camera centre: the null vector of P, by SVD."""
    C = np.linalg.svd(P)[2][-1]
    return C[:3] / C[3]


def fundamental_cv(P1, P2) -> np.ndarray:
    """F in OpenCV's convention x2^T F x1 = 0, F = [e2]_x P2 P1^+ (Hartley &
    Zisserman, eq. 9.1), unit Frobenius norm."""
    C1 = np.append(centre(P1), 1.0)
    e2 = P2 @ C1
    e2x = np.array([[0, -e2[2], e2[1]], [e2[2], 0, -e2[0]], [-e2[1], e2[0], 0]])
    F = e2x @ P2 @ np.linalg.pinv(P1)
    return F / np.linalg.norm(F)


def two_view_rig(kind: str, rng: np.random.Generator):
    """(P1, P2) for a named geometry, and a function that draws N points in
    front of both cameras."""
    if kind == "convergent":
        P1 = camera(np.eye(3), (0, 0, 0))
        P2 = camera(rotation((0, -0.25, 0)), (1.2, 0.1, 0.0))
        lo, hi = (-1.5, -1.5, 4.0), (1.5, 1.5, 7.0)
    elif kind == "rectified":  # pure sideways translation: epipoles at infinity
        P1 = camera(np.eye(3), (0, 0, 0))
        P2 = camera(np.eye(3), (0.8, 0, 0))
        lo, hi = (-2.0, -2.0, 4.0), (2.0, 2.0, 9.0)
    elif kind == "forward":  # motion along the optical axis: epipoles in the image
        P1 = camera(np.eye(3), (0, 0, 0))
        P2 = camera(rotation((0.02, 0.03, 0)), (0.1, 0.05, 1.0))
        lo, hi = (-3.0, -3.0, 5.0), (3.0, 3.0, 9.0)
    elif kind == "general":  # random intrinsics and pose
        K1 = np.array([[rng.uniform(400, 900), 0, rng.uniform(300, 700)],
                       [0, rng.uniform(400, 900), rng.uniform(300, 700)], [0, 0, 1]])
        K2 = np.array([[rng.uniform(400, 900), 0, rng.uniform(300, 700)],
                       [0, rng.uniform(400, 900), rng.uniform(300, 700)], [0, 0, 1]])
        P1 = camera(rotation(rng.normal(0, 0.05, 3)), rng.normal(0, 0.2, 3), K1)
        C2 = rng.normal(0, 0.2, 3) + (rng.uniform(0.7, 1.5), 0, 0)
        P2 = camera(rotation(rng.normal(0, 0.05, 3) + (0, -0.15, 0)), C2, K2)
        lo, hi = (-1.5, -1.5, 4.0), (1.5, 1.5, 8.0)
    else:
        raise ValueError(kind)

    def points(n):
        return rng.uniform(lo, hi, (n, 3))

    return P1, P2, points


def three_view_rig(rng: np.random.Generator):
    """Three convergent cameras and a point sampler."""
    Ps = [
        camera(rotation((0, 0.2, 0)), (-1.0, 0, 0)),
        camera(rotation((0.15, 0, 0)), (0, -0.8, 0.2)),
        camera(rotation((0, -0.2, 0.05)), (1.0, 0.1, 0)),
    ]

    def points(n):
        return rng.uniform((-1.5, -1.5, 4.0), (1.5, 1.5, 7.0), (n, 3))

    return Ps, points


def dlt(Ps, xs) -> np.ndarray:
    """Homogeneous least-squares triangulation (eq. 40) in numpy, (N, 3)."""
    n = len(xs[0])
    A = np.empty((n, 2 * len(Ps), 4))
    for k, (P, x) in enumerate(zip(Ps, xs)):
        A[:, 2 * k] = x[:, :1] * P[2] - P[0]
        A[:, 2 * k + 1] = x[:, 1:2] * P[2] - P[1]
    A /= np.linalg.norm(A, axis=2, keepdims=True)
    Xh = np.linalg.svd(A)[2][:, -1]
    return Xh[:, :3] / Xh[:, 3:4]


def levenberg_marquardt(Ps, xs, X0, iterations=50) -> np.ndarray:
    """Minimise the reprojection error over X for every point at once,
    started at X0 (N, 3): an independent minimiser to check optimality.
    A start on a principal plane (no finite error) keeps its place, and a
    rank-deficient step goes through the pseudo-inverse."""
    X = X0.copy()
    lam = np.full(len(X), 1e-3)
    with np.errstate(all="ignore"):
        E = _finite_error(Ps, xs, X)
        for _ in range(iterations):
            H = np.zeros((len(X), 3, 3))
            g = np.zeros((len(X), 3))
            for P, x in zip(Ps, xs):
                p = X @ P[:, :3].T + P[:, 3]
                u = p[:, :2] / p[:, 2:3]
                J = (P[None, :2, :3] - u[:, :, None] * P[None, 2:3, :3]) / p[:, 2:3, None]
                r = x - u
                H += np.einsum("nri,nrj->nij", J, J)
                g += np.einsum("nri,nr->ni", J, r)
            bad = ~(np.isfinite(H).all(axis=(1, 2)) & np.isfinite(g).all(axis=1))
            H[bad], g[bad] = np.eye(3), 0.0
            Hd = H + lam[:, None, None] * np.einsum("nii->ni", H)[:, :, None] * np.eye(3)
            try:
                step = np.linalg.solve(Hd, g[:, :, None])[:, :, 0]
            except np.linalg.LinAlgError:
                step = np.einsum("nij,nj->ni", np.linalg.pinv(Hd), g)
            Xn = X + step
            En = _finite_error(Ps, xs, Xn)
            better = En < E
            X[better], E[better] = Xn[better], En[better]
            lam = np.where(better, lam * 0.3, lam * 10.0)
    return X


def _finite_error(Ps, xs, X) -> np.ndarray:
    """reprojection_error with inf where it is not finite."""
    E = reprojection_error(Ps, xs, X)
    return np.where(np.isfinite(E), E, np.inf)
