"""optri.triangulate(): any number of points seen by 2 .. MAX_VIEWS cameras."""

from __future__ import annotations

import numbers
import re
from dataclasses import dataclass, field

import numpy as np

from . import _checks, _core
from ._status import Status

_METHODS = {"optimal": 0, "linear": 1}
_SOLVERS = {"paper": 0, "normal": 1, "fast": 2}


@dataclass(frozen=True, eq=False)
class TriangulationResult:
    """What ``optri.triangulate()`` returns for N points in V views.

    Attributes:
        points:     (N, 3) float64, the 3-D points in the frame of the P matrices.
        err_px2:    (N,) float64, reprojection error sum_k ||x_k - corrected_k||^2
                    in pixels^2 (the quantity the optimal method minimises).
        status:     (N,) int32, one ``optri.Status`` code per point; compare
                    with the enum (``res.status == Status.OK``) or name them
                    with ``res.status_names()``.
        iterations: (N,) int32, correction iterations (0 for the linear method).
        corrected:  list of V arrays (N, 2) float64: the corrected image points,
                    which are the projections of ``points`` into each view.
        method:     "optimal" or "linear": the method that produced the numbers
                    (optimal with more than 3 views falls back to linear).
        degenerate_rig: True when two camera centres coincide; every point then
                    reports ``Status.DEGENERATE``.
    """

    points: np.ndarray
    err_px2: np.ndarray
    status: np.ndarray
    iterations: np.ndarray
    corrected: list = field(repr=False)
    method: str = "optimal"
    degenerate_rig: bool = False

    def __len__(self) -> int:
        return len(self.points)

    @property
    def ok(self) -> np.ndarray:
        """(N,) bool: the points with ``Status.OK``."""
        return self.status == Status.OK

    def status_names(self) -> list:
        """The status of every point as its ``Status`` name, e.g. ``'OK'``."""
        return [Status(int(s)).name for s in self.status]

    def __repr__(self) -> str:
        codes, counts = np.unique(self.status, return_counts=True)
        summary = ", ".join(f"{Status(int(c)).name}: {n}" for c, n in zip(codes, counts))
        return (
            f"TriangulationResult({len(self)} points, {len(self.corrected)} views, "
            f"method={self.method!r}, status {{{summary}}})"
        )


def triangulate(
    Ps,
    points,
    method: str = "optimal",
    f0: float = _core.DEFAULT_F0,
    *,
    solver: str | None = None,
    max_iterations: int | None = None,
    tol: float | None = None,
) -> TriangulationResult:
    """Triangulate N points, each seen in every one of V views.

    Args:
        Ps:      V pixel projection matrices, each (3, 4) (a list, or a
                 (V, 3, 4) array), 2 <= V <= ``optri.MAX_VIEWS``.  Pixels
                 follow the matrices: x_pix ~ P @ (X, Y, Z, 1).
        points:  V arrays (N, 2) of pixel points (a list, or a (V, N, 2)
                 array); row i of every view is the same 3-D point.  Any real
                 dtype; computed in float64.
        method:  "optimal": maximum-likelihood, the reprojection error is
                 minimised (optimal correction for 2 and 3 views).  With more
                 than 3 views this version of the core serves only the linear
                 method, which is then used (see ``result.method``).
                 "linear": homogeneous least squares (DLT) on the raw pixels,
                 what cv2.triangulatePoints computes.
        f0:      the scale constant of the normalisation, about the image size;
                 it conditions the arithmetic, the results do not depend on it.
        solver:  three views only, all reach the same optimum: "fast" (four of
                 the nine trilinear equations, closed-form rank-3 step; the
                 default), "paper" (the paper's 9x9 generalised inverse) or
                 "normal" (the equivalent 6x6 eigensystem).  None: the core's
                 default.
        max_iterations, tol: correction stopping rule; None for the core's
                 defaults (``_core.options_default()``).

    Returns:
        ``TriangulationResult`` with points (N, 3), err_px2 (N,), status (N,),
        iterations (N,) and corrected, a list of V arrays (N, 2).  A point with
        NaN/Inf coordinates gets ``Status.ERR_NONFINITE`` and NaN outputs; the
        other points are unaffected.

    Raises:
        ValueError: a wrong shape, a camera matrix holding NaN/Inf or of rank
            below 3, an unknown method, a bad option.
        TypeError: an input that is not an array of real numbers.

    The core runs the whole batch in C with the GIL released: other Python
    threads keep running, and several threads can triangulate at once.
    """
    if method not in _METHODS:
        raise ValueError(f"method must be 'optimal' or 'linear', got {method!r}")
    if solver is not None and solver not in _SOLVERS:
        raise ValueError(f"solver must be 'fast', 'paper' or 'normal', got {solver!r}")
    cams = _checks.sequence(Ps, "Ps", 3)
    views = _checks.sequence(points, "points", 3)
    if not 2 <= len(cams) <= _core.MAX_VIEWS:
        raise ValueError(f"Ps: {len(cams)} cameras; optri takes 2 to {_core.MAX_VIEWS}")
    if len(views) != len(cams):
        raise ValueError(f"points: {len(views)} views for {len(cams)} cameras in Ps")
    P = np.stack([_checks.camera(c, f"Ps[{k}]") for k, c in enumerate(cams)])
    pts = [_checks.real_array(v, f"points[{k}]") for k, v in enumerate(views)]
    for k, v in enumerate(pts):
        if v.ndim != 2 or v.shape[1] != 2:
            raise ValueError(f"points[{k}]: expected shape (N, 2), got {v.shape}")
        if len(v) != len(pts[0]):
            raise ValueError(f"points[{k}]: {len(v)} points, but points[0] has {len(pts[0])}")
    x = np.empty((len(pts[0]), len(pts), 2), dtype=np.float64)
    for k, v in enumerate(pts):
        x[:, k, :] = v
    return run(P, x, method, f0, solver, max_iterations, tol)


def run(P, x, method, f0, solver=None, max_iterations=None, tol=None, names=None):
    """Call the C layer on checked arrays: P (V, 3, 4), x (N, V, 2) float64.

    ``names`` renames the cameras in error messages (cv2-style wrappers call
    them projMatr1, projMatr2 rather than Ps[0], Ps[1]).
    """
    defaults = _core.options_default()
    if not isinstance(f0, numbers.Real):
        raise TypeError(f"f0 must be a number, got {type(f0).__name__}")
    f0 = float(f0)
    opts = dict(
        solver=defaults["solver"] if solver is None else _SOLVERS[solver],
        max_iterations=defaults["max_iterations"] if max_iterations is None else max_iterations,
        tol=defaults["tol"] if tol is None else tol,
    )
    used = method
    try:
        try:
            out = _core.triangulate(P, x, _METHODS[method], f0, **opts)
        except NotImplementedError:
            if method != "optimal":
                raise
            # The core serves optimal correction for 2 and 3 views; beyond
            # that the linear method is the honest answer it can give.
            used = "linear"
            out = _core.triangulate(P, x, _METHODS["linear"], f0, **opts)
    except ValueError as e:
        if names is None:
            raise
        msg = re.sub(r"Ps\[(\d+)\]", lambda m: names[int(m.group(1))], str(e))
        raise ValueError(msg) from None
    X, err, status, iters, corr, rig_status = out
    return TriangulationResult(
        points=X,
        err_px2=err,
        status=status,
        iterations=iters,
        corrected=[np.ascontiguousarray(corr[:, k, :]) for k in range(corr.shape[1])],
        method=used,
        degenerate_rig=rig_status == Status.DEGENERATE,
    )
