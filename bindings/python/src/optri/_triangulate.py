"""optri.triangulate(): any number of points seen by 2 .. MAX_VIEWS cameras,
each in any two or more of them."""

from __future__ import annotations

import numbers
from dataclasses import dataclass, field

import numpy as np

from . import _checks, _core
from ._status import Status

# The Python names of the core's enums (optri_method_t, optri_solver_t).
_METHODS = {"optimal": 0, "linear": 1}
_SOLVERS = {"paper": 0, "normal": 1, "fast": 2}
_METHOD_NAMES = {v: k for k, v in _METHODS.items()}


@dataclass(frozen=True, eq=False)
class TriangulationResult:
    """What ``optri.triangulate()`` returns for N points in V views.

    Attributes:
        points:     (N, 3) float64, the 3-D points in the frame of the P matrices
                    (not finite for a point at infinity).
        points_h:   (N, 4) float64, the same points homogeneous, unit norm, w >= 0;
                    a point at infinity has w = 0 and the direction in front of
                    the first camera (the convention of optri.triangulatePoints).
        err_px2:    (N,) float64, reprojection error sum_k ||x_k - corrected_k||^2
                    in pixels^2 (the quantity the optimal method minimises).
        status:     (N,) int32, one ``optri.Status`` code per point; compare
                    with the enum (``res.status == Status.OK``) or name them
                    with ``res.status_names()``.
        iterations: (N,) int32, correction iterations (0 for the linear method).
        corrected:  list of V arrays (N, 2) float64: the corrected image points,
                    which are the projections of ``points`` into each view (NaN
                    in a view the point lacks).
        method:     "optimal" or "linear": the method that produced the numbers
                    (optimal falls back to linear for view counts the core's
                    optimal method does not serve, ``optri.method_max_views``).
        views:      (N,) uint32, bit k set when view k was used (the views
                    whose point was not a NaN pair, less those the outlier
                    rule left out).
        rejected:   (N,) uint32, bit k set when the outlier rule (``robust``
                    or ``robust_sigma``) left view k out; 0 without a rule.
        covariance: (N, 3, 3) float64, the first-order covariance of each point
                    (the KCR bound: sigma^2 (sum_k A_k^T A_k)^-1 over its views,
                    A_k the 2 x 3 Jacobian of view k's pixel projection), in
                    world units^2; NaN where a point has none (``DEGENERATE``:
                    the data do not determine it; bad input).  None unless asked
                    for (``covariance=True``).  It is first-order: below a few
                    degrees of ``angle_deg`` it underestimates the spread (the
                    README's table), and with sigma estimated from few views its
                    (X - X_true)^T V^-1 (X - X_true) has heavy tails.
        sigma_px:   (N,) float64, the pixel noise each covariance used; None
                    unless asked for.
        sigma_estimated: True when ``sigma_px`` is each point's own estimate
                    sqrt(err_px2 / (2n - 3)) for its n views, False when it is
                    the caller's ``sigma``.  An estimate from one point's
                    residual is noisy: (X - X_true)^T V^-1 (X - X_true) is then
                    3 F(3, 2n - 3), of infinite mean for two views (measured:
                    mean 8.7e5, median 5.2, 42 % above the chi2(3) 95 % point)
                    and mean 9 for three; give ``sigma`` when it is known
                    (README, "Measured results").
        angle_deg:  (N,) float64, the triangulation angle: the largest angle
                    between two of the point's rays, degrees (COLMAP's); 0 at
                    infinity, NaN without a point.
    """

    points: np.ndarray
    points_h: np.ndarray
    err_px2: np.ndarray
    status: np.ndarray
    iterations: np.ndarray
    corrected: list = field(repr=False)
    method: str = "optimal"
    views: np.ndarray = field(default=None, repr=False)
    covariance: np.ndarray | None = field(default=None, repr=False)
    sigma_px: np.ndarray | None = field(default=None, repr=False)
    sigma_estimated: bool = False
    rejected: np.ndarray = field(default=None, repr=False)
    angle_deg: np.ndarray | None = field(default=None, repr=False)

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
    threads: int | None = None,
    covariance: bool = False,
    sigma: float | None = None,
    robust: float | None = None,
    robust_sigma: float | None = None,
    confidence: float | None = None,
    max_rejected: int | None = None,
    min_angle: float | None = None,
) -> TriangulationResult:
    """Triangulate N points, each seen in two or more of V views.

    Args:
        Ps:      V pixel projection matrices, each (3, 4) (a list, or a
                 (V, 3, 4) array), 2 <= V <= ``optri.MAX_VIEWS``.  Pixels
                 follow the matrices: x_pix ~ P @ (X, Y, Z, 1).
        points:  V arrays (N, 2) of pixel points (a list, or a (V, N, 2)
                 array); row i of every view is the same 3-D point, and a NaN
                 pair (both coordinates NaN) marks a view that point lacks.
                 Any real dtype; computed in float64.
        method:  "optimal": maximum-likelihood, the reprojection error is
                 minimised -- optimal correction for two and three views, its
                 N-view form beyond, each answer proved or checked to be the
                 global minimum (2 to ``optri.method_max_views("optimal")``
                 views; a point is triangulated from the views it has).
                 "linear": homogeneous least squares (DLT) on the raw pixels,
                 what cv2.triangulatePoints computes.
        f0:      the scale constant of the normalisation, about the image size;
                 it conditions the arithmetic, the results do not depend on it.
        solver:  three or more views, all reach the same optimum: "fast" (the
                 default; three views: four of the nine trilinear equations,
                 closed-form rank-3 step; more: Newton on the 3-D point),
                 "paper" (the paper's generalised inverse: 9x9 for three views,
                 the stacked consecutive triplets with rank 2N - 3 for N) or
                 "normal" (the equivalent eigensystem of J^T J).  None: the
                 core's default.
        max_iterations, tol: correction stopping rule; None for the core's
                 defaults (``_core.options_default()``).
        threads: worker threads of the batch, 0 for one per CPU; None for the
                 core's default (1).  The results do not depend on it.
        covariance: also compute each point's covariance (``result.covariance``);
                 NaN for a point whose status says the data do not determine
                 it (``Status.DEGENERATE``) or that has no point.
        sigma:   the pixel noise for it (standard deviation of each coordinate),
                 the core's rule: 0 or None to estimate it for each point from
                 its own residual, else from ``optri.SIGMA_MIN`` to
                 ``optri.SIGMA_MAX`` (1e-6 to 1e6) pixels.  Only with
                 ``covariance=True`` (as the CLI's --sigma only with
                 --covariance).
        robust:  an outlier rule, in pixels: a view is an inlier when its own
                 reprojection error is at most this.  A point that fails is
                 answered from the largest set of its views that passes
                 (least error among sets of one size), each set solved to its
                 global minimum; ``result.rejected`` names the views left out
                 and the status is ``Status.VIEWS_LEFT_OUT``, or
                 ``Status.NO_INLIERS`` when no set of two views passes.
        robust_sigma: the same rule as a chi-square test: a set of n views
                 passes when err_px2 / robust_sigma^2 is at most the
                 ``confidence`` quantile of chi^2 with 2n - 3 degrees of
                 freedom.  At most one of robust and robust_sigma.
        confidence: for robust_sigma, in (0, 1); None: the core's 0.999.
        max_rejected: the most views a point may lose (the cost of a failing
                 n-view point is up to sum C(n, r), r <= max_rejected, solves);
                 None: the core's 2.
        min_angle: opt-in flag, degrees (0 to 180; None or 0: off): a point that
                 would be ``Status.OK`` (or ``Status.VIEWS_LEFT_OUT``, its
                 ``rejected`` kept) and whose ``angle_deg`` is below it is
                 ``Status.SMALL_ANGLE`` instead (COLMAP's min_tri_angle), the
                 core's ``min_angle_deg``.

    Returns:
        ``TriangulationResult`` with points (N, 3), err_px2 (N,), status (N,),
        iterations (N,), corrected, a list of V arrays (N, 2), views (N,) and,
        when asked for, covariance (N, 3, 3) and sigma_px (N,).  A point with
        an Inf, a lone NaN (one coordinate of a pair) gets
        ``Status.ERR_NONFINITE``, one with fewer than two views
        ``Status.ERR_SIZE``, both with NaN outputs; the other points are
        unaffected.

    Raises:
        ValueError: a wrong shape, a camera matrix holding NaN/Inf or of rank
            below 3, camera centres from which the method determines no point
            (two coincide, for the optimal method; all, for the linear one),
            an unknown method, an option out of the core's range (the message
            names it and gives the range).
        TypeError: an input that is not an array of real numbers, an option
            of the wrong type.

    The core runs the whole batch in C with the GIL released: other Python
    threads keep running, and several threads can triangulate at once.
    """
    cams = _checks.sequence(Ps, "Ps", 3)
    views = _checks.sequence(points, "points", 3)
    if len(views) != len(cams):
        raise ValueError(f"points: {len(views)} views for {len(cams)} cameras in Ps")
    P = np.stack([_checks.camera(c, f"Ps[{k}]") for k, c in enumerate(cams)]) if cams else \
        np.zeros((0, 3, 4))
    pts = [_checks.real_array(v, f"points[{k}]") for k, v in enumerate(views)]
    for k, v in enumerate(pts):
        if v.ndim != 2 or v.shape[1] != 2:
            raise ValueError(f"points[{k}]: expected shape (N, 2), got {v.shape}")
        if len(v) != len(pts[0]):
            raise ValueError(f"points[{k}]: {len(v)} points, but points[0] has {len(pts[0])}")
    x = np.empty((len(pts[0]) if pts else 0, len(pts), 2), dtype=np.float64)
    for k, v in enumerate(pts):
        x[:, k, :] = v
    if not isinstance(covariance, (bool, np.bool_)):
        raise TypeError(f"covariance must be True or False, got {type(covariance).__name__}")
    if robust is not None and robust_sigma is not None:
        raise ValueError("give one of robust and robust_sigma, not both")
    rule = None
    if robust is not None:
        rule = (_ROBUST_PX, _real(robust, "robust"))
    elif robust_sigma is not None:
        rule = (_ROBUST_CHI2, _real(robust_sigma, "robust_sigma"))
    elif confidence is not None or max_rejected is not None:
        raise ValueError("confidence and max_rejected need robust or robust_sigma")
    if sigma is not None and not covariance:
        raise ValueError(f"sigma sets the pixel noise of covariance=True, which is not given "
                         f"(got sigma={sigma!r})")
    return run(P, x, method, f0, solver, max_iterations, tol, threads,
               covariance=bool(covariance), sigma=sigma, rule=rule,
               confidence=confidence, max_rejected=max_rejected, min_angle=min_angle)


def _enum(value, table, name):
    """The core's code for one of our names; the message's rule is the core's."""
    if isinstance(value, str) and value in table:
        return table[value]
    raise ValueError(f"{name} {_core.option_rule(name)}, got {value!r}")


def _real(value, name):
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise TypeError(f"{name} must be a number, got {type(value).__name__}")
    return float(value)


def _whole(value, name):
    # numpy integers are fine; a float (even 3.0) or a bool is not.
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name} must be an int, got {type(value).__name__}")
    return int(value)


# The core's optri_robust_t.
_ROBUST_OFF, _ROBUST_PX, _ROBUST_CHI2 = 0, 1, 2


def run(P, x, method, f0, solver=None, max_iterations=None, tol=None, threads=None,
        names=None, covariance=False, sigma=None, rule=None, confidence=None,
        max_rejected=None, min_angle=None):
    """Call the C layer on checked arrays: P (V, 3, 4), x (N, V, 2) float64.

    The ranges of the options are checked by the core; this maps our names
    to its codes and fills in its defaults.  ``names`` names the cameras in
    error messages (cv2-style wrappers call them projMatr1, projMatr2 rather
    than Ps[0], Ps[1]).  Views the optimal method does not serve get the
    linear method (``result.method`` says which ran).
    """
    d = _core.options_default()
    out = _core.triangulate(
        P, x,
        _enum(method, _METHODS, "method"),
        _real(f0, "f0"),
        d["solver"] if solver is None else _enum(solver, _SOLVERS, "solver"),
        d["max_iterations"] if max_iterations is None else _whole(max_iterations,
                                                                  "max_iterations"),
        d["tol"] if tol is None else _real(tol, "tol"),
        d["threads"] if threads is None else _whole(threads, "threads"),
        names=names,
        fallback=True,
        covariance=covariance,
        sigma=0.0 if sigma is None else _real(sigma, "sigma"),
        robust=_ROBUST_OFF if rule is None else rule[0],
        robust_px=0.0 if rule is None else rule[1],
        confidence=d["confidence"] if confidence is None else _real(confidence, "confidence"),
        max_rejected=d["max_rejected"] if max_rejected is None else _whole(max_rejected,
                                                                           "max_rejected"),
        min_angle=0.0 if min_angle is None else _real(min_angle, "min_angle"),
    )
    X, Xh, err, status, iters, corr, used, views, cov, sig, rejected, angle = out
    return TriangulationResult(
        points=X,
        points_h=Xh,
        err_px2=err,
        status=status,
        iterations=iters,
        corrected=[np.ascontiguousarray(corr[:, k, :]) for k in range(corr.shape[1])],
        method=_METHOD_NAMES[used],
        views=views,
        covariance=cov,
        sigma_px=sig,
        angle_deg=angle,
        sigma_estimated=bool(covariance) and (sigma is None or float(sigma) == 0.0),
        rejected=rejected,
    )


def method_max_views(method: str) -> int:
    """The largest number of views ``method`` ("optimal" or "linear") serves in
    this version of the core (the smallest is 2); the core's answer
    (optri_method_max_views)."""
    return _core.method_max_views(_enum(method, _METHODS, "method"))
