"""optri.triangulate(): the result object, two to N views, against numpy and cv2."""

import re
from pathlib import Path

import cv2
import numpy as np
import pytest

import optri
from optri import Status
from scenegen import (camera, dlt, levenberg_marquardt, project, reprojection_error, rotation,
                      three_view_rig, two_view_rig)

STATUS_H = Path(__file__).resolve().parents[2] / "lib" / "include" / "optri" / "status.h"


def noisy_views(Ps, X, sigma, rng):
    return [project(P, X) + rng.normal(0, sigma, (len(X), 2)) for P in Ps]


@pytest.mark.parametrize("n", [0, 1, 100])
@pytest.mark.parametrize("views", [2, 3])
def test_result_has_the_documented_shapes_and_dtypes(n, views, rng):
    if views == 2:
        P1, P2, draw = two_view_rig("convergent", rng)
        Ps = [P1, P2]
    else:
        Ps, draw = three_view_rig(rng)
    X = draw(n)
    res = optri.triangulate(Ps, [project(P, X) for P in Ps])
    assert isinstance(res, optri.TriangulationResult)
    assert res.points.shape == (n, 3) and res.points.dtype == np.float64
    assert res.err_px2.shape == (n,) and res.err_px2.dtype == np.float64
    assert res.status.shape == (n,) and res.status.dtype == np.int32
    assert res.iterations.shape == (n,) and res.iterations.dtype == np.int32
    assert len(res.corrected) == views
    assert all(c.shape == (n, 2) and c.dtype == np.float64 for c in res.corrected)
    assert len(res) == n and res.method == "optimal"


def test_three_noise_free_views_give_the_true_points(rng):
    Ps, draw = three_view_rig(rng)
    X = draw(500)
    res = optri.triangulate(Ps, [project(P, X) for P in Ps])
    np.testing.assert_allclose(res.points, X, atol=1e-9)
    assert (res.status == Status.OK).all()
    assert res.err_px2.max() < 1e-16


@pytest.mark.parametrize("views", [2, 3])
def test_noisy_optimum_is_not_beaten_by_an_independent_minimiser(views, rng):
    if views == 2:
        P1, P2, draw = two_view_rig("general", rng)
        Ps = [P1, P2]
    else:
        Ps, draw = three_view_rig(rng)
    X = draw(2000)
    xs = noisy_views(Ps, X, 2.0, rng)
    res = optri.triangulate(Ps, xs)
    E = reprojection_error(Ps, xs, res.points)
    # Levenberg-Marquardt in numpy from the linear solution and from starts
    # pushed 20% along the depth, both ways: none may find a lower error.
    starts = [dlt(Ps, xs), dlt(Ps, xs) * 1.2, dlt(Ps, xs) * 0.8]
    for X0 in starts:
        E_lm = reprojection_error(Ps, xs, levenberg_marquardt(Ps, xs, X0))
        assert np.all(E <= E_lm * (1 + 1e-9) + 1e-12), np.max(E - E_lm)
    # ... and the minimiser from the linear start agrees with it.
    X_lm = levenberg_marquardt(Ps, xs, starts[0])
    np.testing.assert_allclose(res.points, X_lm, atol=1e-7)


@pytest.mark.parametrize("views", [2, 3])
def test_err_px2_and_corrected_points_are_the_reprojections_of_the_points(views, rng):
    if views == 2:
        P1, P2, draw = two_view_rig("convergent", rng)
        Ps = [P1, P2]
    else:
        Ps, draw = three_view_rig(rng)
    X = draw(300)
    xs = noisy_views(Ps, X, 1.5, rng)
    for method in ("optimal", "linear"):
        res = optri.triangulate(Ps, xs, method=method)
        np.testing.assert_allclose(res.err_px2, reprojection_error(Ps, xs, res.points),
                                   rtol=1e-9, atol=1e-12)
        for P, c in zip(Ps, res.corrected):
            np.testing.assert_allclose(c, project(P, res.points), atol=1e-8)


@pytest.mark.parametrize("views,dof", [(2, 1), (3, 3)])
def test_mean_error_over_sigma_squared_is_the_chi_square_degrees_of_freedom(views, dof, rng):
    # lib/doc/math.md: f0^2 E / sigma^2 is chi-square with 2N - 3 degrees of freedom to
    # first order, so its mean is 1 for two views and 3 for three.
    if views == 2:
        P1, P2, draw = two_view_rig("convergent", rng)
        Ps = [P1, P2]
    else:
        Ps, draw = three_view_rig(rng)
    X = draw(20000)
    res = optri.triangulate(Ps, noisy_views(Ps, X, 1.0, rng))
    # standard error of the mean: sqrt(2 dof / 20000) <= 0.018
    assert abs(res.err_px2.mean() - dof) < 0.08
    assert 1.5 < res.iterations.mean() < 6


def test_two_view_linear_method_is_cv2_triangulate_points(rng):
    P1, P2, draw = two_view_rig("general", rng)
    X = draw(500)
    x1, x2 = noisy_views([P1, P2], X, 2.0, rng)
    res = optri.triangulate([P1, P2], [x1, x2], method="linear")
    h = cv2.triangulatePoints(P1, P2, x1.T.copy(), x2.T.copy())
    np.testing.assert_allclose(res.points, (h[:3] / h[3]).T, rtol=1e-7)
    assert (res.iterations == 0).all()


def test_results_do_not_depend_on_f0(rng):
    Ps, draw = three_view_rig(rng)
    X = draw(200)
    xs = noisy_views(Ps, X, 1.0, rng)
    ref = optri.triangulate(Ps, xs)
    for f0 in (1.0, 1000.0, 5000.0):
        got = optri.triangulate(Ps, xs, f0=f0)
        np.testing.assert_allclose(got.points, ref.points, atol=1e-8)
        np.testing.assert_allclose(got.err_px2, ref.err_px2, rtol=1e-6, atol=1e-10)


def test_fast_paper_and_normal_solvers_reach_the_same_optimum(rng):
    Ps, draw = three_view_rig(rng)
    X = draw(300)
    xs = noisy_views(Ps, X, 2.0, rng)
    a = optri.triangulate(Ps, xs, solver="paper")
    for other in ("normal", "fast", None):
        b = optri.triangulate(Ps, xs, solver=other)
        np.testing.assert_allclose(a.points, b.points, atol=1e-9)
        np.testing.assert_allclose(a.err_px2, b.err_px2, rtol=1e-9)


def test_lists_arrays_and_integer_pixels_are_equivalent_inputs(rng):
    Ps, draw = three_view_rig(rng)
    X = draw(50)
    xs = [np.round(project(P, X)) for P in Ps]
    ref = optri.triangulate(Ps, xs)
    for Ps_in, xs_in in (
        (np.stack(Ps), np.stack(xs)),
        ([P.tolist() for P in Ps], [x.tolist() for x in xs]),
        (tuple(Ps), [x.astype(np.int32) for x in xs]),
        (Ps, [np.asfortranarray(x) for x in xs]),
    ):
        got = optri.triangulate(Ps_in, xs_in)
        np.testing.assert_array_equal(got.points, ref.points)


def test_more_than_three_views_are_served_and_say_which_method(rng):
    Ps = [camera(rotation((0, a, 0)), (np.sin(a) * -5, 0, 5 - 5 * np.cos(a)))
          for a in (-0.3, -0.1, 0.1, 0.3)]
    X = rng.uniform((-1, -1, 4), (1, 1, 6), (100, 3))
    clean = [project(P, X) for P in Ps]
    res = optri.triangulate(Ps, clean)
    np.testing.assert_allclose(res.points, X, atol=1e-9)
    # The method that ran is the one the core serves for four views.
    served = optri.method_max_views("optimal") >= 4
    assert res.method == ("optimal" if served else "linear")
    assert optri.method_max_views("linear") == optri.MAX_VIEWS
    noisy = noisy_views(Ps, X, 1.0, rng)
    opt = optri.triangulate(Ps, noisy)
    lin = optri.triangulate(Ps, noisy, method="linear")
    if not served:
        np.testing.assert_array_equal(opt.points, lin.points)
        assert (opt.iterations == 0).all()
    else:
        assert np.all(opt.err_px2 <= lin.err_px2 * (1 + 1e-9))


def test_nan_point_reports_non_finite_and_leaves_the_others_alone(rng):
    Ps, draw = three_view_rig(rng)
    X = draw(5)
    xs = [project(P, X) for P in Ps]
    xs[1][3, 1] = np.nan
    xs[2][0, 0] = np.inf
    res = optri.triangulate(Ps, xs)
    assert list(res.status) == [Status.ERR_NONFINITE, 0, 0, Status.ERR_NONFINITE, 0]
    assert res.status_names() == ["ERR_NONFINITE", "OK", "OK", "ERR_NONFINITE", "OK"]
    assert np.isnan(res.points[[0, 3]]).all() and np.isnan(res.err_px2[[0, 3]]).all()
    np.testing.assert_allclose(res.points[[1, 2, 4]], X[[1, 2, 4]], atol=1e-9)
    assert list(res.ok) == [False, True, True, False, True]


def test_point_in_front_of_one_camera_and_behind_the_other_is_flagged(rng):
    P1 = camera(np.eye(3), (0, 0, 0))
    P2 = camera(rotation((0, np.pi, 0)), (0, 0, 10))  # faces P1 across the scene
    X = np.array([[0.3, 0.2, 5.0], [0.1, -0.2, 12.0]])  # the second is behind P2
    res = optri.triangulate([P1, P2], [project(P1, X), project(P2, X)])
    assert res.status[0] == Status.OK
    assert res.status[1] == Status.BEHIND_CAMERA
    np.testing.assert_allclose(res.points, X, atol=1e-8)


def test_coincident_camera_centres_are_refused_as_cpp_and_the_cli_refuse_them(rng):
    # Issue 11, point 3: (P, 2 P) and a turned camera at the same centre.
    P1 = camera(np.eye(3), (0, 0, 0))
    X = rng.uniform((-1, -1, 4), (1, 1, 6), (10, 3))
    for P2 in (2 * P1, camera(rotation((0, 0.2, 0)), (0, 0, 0))):
        xs = [project(P1, X), project(P2, X)]
        for method in ("optimal", "linear"):
            with pytest.raises(ValueError, match="centres coincide"):
                optri.triangulate([P1, P2], xs, method=method)
        with pytest.raises(ValueError, match="centres coincide"):
            optri.triangulatePoints(P1, P2, xs[0].T.copy(), xs[1].T.copy())


def test_linear_method_needs_only_two_distinct_centres(rng):
    P1 = camera(np.eye(3), (0, 0, 0))
    P2 = camera(rotation((0, 0.2, 0)), (0, 0, 0))  # P1's centre
    P3 = camera(rotation((0, -0.3, 0)), (2, 0, 0))
    X = rng.uniform((-1, -1, 4), (1, 1, 6), (10, 3))
    xs = [project(P, X) for P in (P1, P2, P3)]
    with pytest.raises(ValueError, match="two camera centres coincide"):
        optri.triangulate([P1, P2, P3], xs)
    res = optri.triangulate([P1, P2, P3], xs, method="linear")
    assert (res.status == Status.OK).all()
    np.testing.assert_allclose(res.points, X, atol=1e-9)
    # A fourth, distinct view lets the optimal method serve the rig too.
    P4 = camera(rotation((0.2, 0, 0)), (0, 2, 0))
    res4 = optri.triangulate([P1, P2, P3, P4], xs + [project(P4, X)])
    assert res4.method == "optimal" and (res4.status == Status.OK).all()
    np.testing.assert_allclose(res4.points, X, atol=1e-9)
    # Every view at one centre: named as such.
    with pytest.raises(ValueError, match="all camera centres coincide"):
        optri.triangulate([P1, P2, 2 * P1, -P2], [xs[0], xs[1], xs[0], xs[1]])


def test_threads_do_not_change_the_answer(rng):
    Ps, draw = three_view_rig(rng)
    X = draw(5000)  # more than one batch block (1024) per thread
    xs = noisy_views(Ps, X, 1.0, rng)
    ref = optri.triangulate(Ps, xs)
    for threads in (0, 2, 3, optri_max_threads()):
        got = optri.triangulate(Ps, xs, threads=threads)
        np.testing.assert_array_equal(got.points, ref.points)
        np.testing.assert_array_equal(got.status, ref.status)


def optri_max_threads():
    # The core's limit, read from its own message.
    return int(re.search(r"from 0 to (\d+)", optri._core.option_rule("threads")).group(1))


def test_points_h_is_the_unit_norm_homogeneous_point_with_w_nonnegative(rng):
    Ps, draw = three_view_rig(rng)
    X = draw(20)
    res = optri.triangulate(Ps, noisy_views(Ps, X, 1.0, rng))
    h = res.points_h
    np.testing.assert_allclose(np.linalg.norm(h, axis=1), 1.0, rtol=1e-15)
    assert (h[:, 3] >= 0).all()
    np.testing.assert_allclose(h[:, :3] / h[:, 3:], res.points, rtol=1e-12)


def test_status_enum_mirrors_status_h():
    text = STATUS_H.read_text()
    header = {m.group(1): int(m.group(2))
              for m in re.finditer(r"OPTRI_([A-Z_]+)\s*=\s*(-?\d+)", text)}
    assert header == {s.name: int(s) for s in Status}
    words = {"OK": "ok", "ERR_NULL": "null_argument", "ERR_SIZE": "bad_size",
             "ERR_NONFINITE": "non_finite", "ERR_CAMERA": "bad_camera",
             "ERR_OPTION": "bad_option", "ERR_UNSUPPORTED": "unsupported"}
    for name, word in words.items():  # the words status.h promises
        assert Status[name].description == word
    assert all(s.description != "unknown" for s in Status)
    assert Status.ERR_NONFINITE.is_error and not Status.DEGENERATE.is_error


def test_repr_summarises_the_statuses(rng):
    Ps, draw = three_view_rig(rng)
    X = draw(3)
    xs = [project(P, X) for P in Ps]
    xs[0][0, 0] = np.nan
    text = repr(optri.triangulate(Ps, xs))
    assert "3 points" in text and "OK: 2" in text and "ERR_NONFINITE: 1" in text


def test_version_is_the_core_version():
    text = (STATUS_H.parent / "optri.h").read_text()
    parts = [re.search(rf"OPTRI_VERSION_{p}\s+(\d+)", text).group(1)
             for p in ("MAJOR", "MINOR", "PATCH")]
    assert optri.__version__ == ".".join(parts)


# ---- N views, partial tracks, covariance ----------------------------------


def ring_rig(n, rng):
    """n cameras 5 units around the scene, each looking at it, and a point
    sampler."""
    Ps = []
    for k in range(n):
        a = 2 * np.pi * k / n * 0.35 - 0.6
        e = 0.25 * np.sin(3 * k)
        C = np.array([5 * np.sin(a) * np.cos(e), 5 * np.sin(e), 5 - 5 * np.cos(a) * np.cos(e)])
        z = np.array([0.0, 0.0, 5.0]) - C
        z /= np.linalg.norm(z)
        x = np.cross((0, 1, 0), z)
        x /= np.linalg.norm(x)
        R = np.vstack([x, np.cross(z, x), z])
        Ps.append(camera(R, C))

    def points(m):
        return rng.uniform((-1, -1, 4), (1, 1, 6), (m, 3))

    return Ps, points


def kcr(Ps, X, sigma):
    """sigma^2 (sum_k A_k^T A_k)^-1 per point, numpy."""
    H = np.zeros((len(X), 3, 3))
    for P in Ps:
        p = X @ P[:, :3].T + P[:, 3]
        u = p[:, :2] / p[:, 2:3]
        A = (P[None, :2, :3] - u[:, :, None] * P[None, 2:3, :3]) / p[:, 2:3, None]
        H += np.einsum("nri,nrj->nij", A, A)
    return np.asarray(sigma, float).reshape(-1, 1, 1) ** 2 * np.linalg.inv(H)


@pytest.mark.parametrize("n", [4, 6, 10, 16])
def test_n_view_optimum_is_not_beaten_by_an_independent_minimiser(n, rng):
    if n > optri.MAX_VIEWS:
        pytest.skip("a build with fewer views")
    Ps, draw = ring_rig(n, rng)
    X = draw(500)
    xs = noisy_views(Ps, X, 2.0, rng)
    res = optri.triangulate(Ps, xs)
    assert res.method == "optimal" and (res.status == Status.OK).all()
    assert (res.iterations > 0).all()
    E = reprojection_error(Ps, xs, res.points)
    np.testing.assert_allclose(res.err_px2, E, rtol=1e-9)
    for X0 in (dlt(Ps, xs), dlt(Ps, xs) * 1.2, dlt(Ps, xs) * 0.8):
        E_lm = reprojection_error(Ps, xs, levenberg_marquardt(Ps, xs, X0))
        assert np.all(E <= E_lm * (1 + 1e-9) + 1e-12), np.max(E - E_lm)
    lin = optri.triangulate(Ps, xs, method="linear")
    assert np.all(res.err_px2 <= lin.err_px2 * (1 + 1e-12))
    # The paper's solver reaches the same optimum.
    paper = optri.triangulate(Ps, xs[: len(Ps)], solver="paper")
    np.testing.assert_allclose(paper.err_px2, res.err_px2, rtol=1e-8)


def test_a_nan_pair_marks_a_missing_view_and_gives_the_answer_of_the_other_views(rng):
    Ps, draw = ring_rig(6, rng)
    X = draw(60)
    xs = noisy_views(Ps, X, 1.0, rng)
    missing = [(i, (i % 6, (i + 2) % 6) if i % 3 else (i % 6,)) for i in range(60)]
    part = [x.copy() for x in xs]
    for i, ks in missing:
        for k in ks:
            part[k][i] = np.nan
    res = optri.triangulate(Ps, part, covariance=True)
    assert (res.status == Status.OK).all()
    for i, ks in missing:
        keep = [k for k in range(6) if k not in ks]
        assert res.views[i] == sum(1 << k for k in keep)
        sub = optri.triangulate([Ps[k] for k in keep], [xs[k][i:i + 1] for k in keep],
                                covariance=True)
        np.testing.assert_allclose(res.points[i], sub.points[0], rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(res.err_px2[i], sub.err_px2[0], rtol=1e-12)
        np.testing.assert_allclose(res.covariance[i], sub.covariance[0], rtol=1e-9, atol=1e-20)
        for k in ks:
            assert np.isnan(res.corrected[k][i]).all()
    # One view left, or half a pair: bad input for that point only.
    bad = [x.copy() for x in xs]
    for k in range(1, 6):
        bad[k][0] = np.nan
    bad[2][1, 0] = np.nan
    r = optri.triangulate(Ps, bad)
    assert r.status[0] == Status.ERR_SIZE and r.status[1] == Status.ERR_NONFINITE
    assert (r.status[2:] == Status.OK).all() and r.views[0] == 0


def test_covariance_is_the_kcr_bound_with_the_given_or_the_estimated_sigma(rng):
    Ps, draw = ring_rig(5, rng)
    X = draw(300)
    xs = noisy_views(Ps, X, 1.0, rng)
    plain = optri.triangulate(Ps, xs)
    assert plain.covariance is None and plain.sigma_px is None and not plain.sigma_estimated
    given = optri.triangulate(Ps, xs, covariance=True, sigma=0.7)
    assert given.covariance.shape == (300, 3, 3) and given.covariance.dtype == np.float64
    assert not given.sigma_estimated and (given.sigma_px == 0.7).all()
    np.testing.assert_allclose(given.covariance, kcr(Ps, given.points, 0.7), rtol=1e-9)
    est = optri.triangulate(Ps, xs, covariance=True)
    assert est.sigma_estimated
    np.testing.assert_allclose(est.sigma_px, np.sqrt(est.err_px2 / (2 * 5 - 3)), rtol=1e-12)
    np.testing.assert_allclose(est.covariance, kcr(Ps, est.points, est.sigma_px), rtol=1e-9)
    for bad, exc in ((-1.0, ValueError), (np.inf, ValueError), (1e-300, ValueError),
                     (1e300, ValueError), (np.nan, ValueError), ("1", TypeError)):
        with pytest.raises(exc, match="sigma"):
            optri.triangulate(Ps, xs, covariance=True, sigma=bad)
    with pytest.raises(TypeError, match="covariance"):
        optri.triangulate(Ps, xs, covariance="yes")


def test_sigma_follows_the_core_rule_as_the_cli_does(rng):
    # Issue 21, point 3: sigma = 0 means "estimate" (as --sigma 0), a sigma
    # without covariance=True is refused (as --sigma without --covariance),
    # and the message for a refused sigma is the core's rule, which names
    # the range and does not offer a value it refuses.
    Ps, draw = ring_rig(4, rng)
    X = draw(50)
    xs = noisy_views(Ps, X, 1.0, rng)
    est = optri.triangulate(Ps, xs, covariance=True)
    zero = optri.triangulate(Ps, xs, covariance=True, sigma=0)
    assert zero.sigma_estimated
    np.testing.assert_array_equal(zero.covariance, est.covariance)
    np.testing.assert_array_equal(zero.sigma_px, est.sigma_px)
    with pytest.raises(ValueError, match="sigma .* covariance=True, which is not given"):
        optri.triangulate(Ps, xs, sigma=0.5)
    with pytest.raises(ValueError) as e:
        optri.triangulate(Ps, xs, covariance=True, sigma=np.inf)
    assert str(e.value) == ("sigma must be 0 (estimated from each point's residual) or from "
                            "1e-6 to 1e6 pixels, got inf")
    assert (optri.SIGMA_MIN, optri.SIGMA_MAX) == (1e-6, 1e6)
    # Across the range the covariance is sigma^2 times numpy's KCR bound at sigma 1.
    for sigma in (optri.SIGMA_MIN, 1.0, optri.SIGMA_MAX):
        res = optri.triangulate(Ps, xs, covariance=True, sigma=sigma)
        assert np.isfinite(res.covariance).all() and (res.covariance[:, 0, 0] > 0).all()
        np.testing.assert_allclose(res.covariance, kcr(Ps, res.points, sigma), rtol=1e-9)


def test_track_in_two_views_of_one_centre_has_nan_covariance(rng):
    # Issue 21, point 1: two views sharing one centre fix no point; the
    # status says degenerate and the covariance is NaN, sigma given or not.
    def cam(C, target):
        z = np.asarray(target, float) - C
        z /= np.linalg.norm(z)
        x = np.cross((0, 1, 0), z)
        x /= np.linalg.norm(x)
        R = np.vstack([x, np.cross(z, x), z])
        K = np.array([[600.0, 0, 500], [0, 600, 500], [0, 0, 1]])
        return K @ np.hstack([R, -R @ np.asarray(C, float).reshape(3, 1)])

    C0 = np.array([0.0, 0, -5])
    Ps = [cam(C0, (0, 0, 0)), cam(C0, (0.3, 0.1, 0)), cam(np.array([4.0, 0, -3]), (0, 0, 0)),
          cam(np.array([-4.0, 1, -3]), (0, 0, 0))]
    X = np.array([[0.2, -0.1, 0.4], [0.0, 0.1, 0.2]])
    xs = noisy_views(Ps, X, 0.5, rng)
    xs[2][0] = xs[3][0] = np.nan  # point 0: only the two views of one centre
    for sigma in (0.5, None):
        res = optri.triangulate(Ps, xs, covariance=True, sigma=sigma)
        assert res.status[0] == Status.DEGENERATE and res.status[1] == Status.OK
        assert np.isnan(res.covariance[0]).all() and np.isnan(res.sigma_px[0])
        assert np.isfinite(res.covariance[1]).all()


def test_covariance_is_honest_over_many_trials(rng):
    # (X - X_true)^T V^-1 (X - X_true): chi-squared(3) with the true sigma
    # (mean 3, variance 6); 3 F(3, d), d = 2n - 3, with each point's own
    # estimate (mean 3 d / (d - 2)).  5 standard errors.
    n_views, n = 6, 20000
    Ps, draw = ring_rig(n_views, rng)
    X = draw(n)
    xs = noisy_views(Ps, X, 1.0, rng)
    d = 2 * n_views - 3
    for sigma, want, var in ((1.0, 3.0, 6.0),
                             (None, 3 * d / (d - 2), 6 * d * d * (d + 1) / ((d - 2) ** 2 * (d - 4)))):
        res = optri.triangulate(Ps, xs, covariance=True, sigma=sigma)
        e = res.points - X
        q = np.einsum("ni,nij,nj->n", e, np.linalg.inv(res.covariance), e)
        assert abs(q.mean() - want) <= 5 * np.sqrt(var / n), (sigma, q.mean(), want)


def _line_rig(n, angle_deg, range_=5.0):
    """n cameras on a line across the view, the outer two seeing the origin
    at angle_deg from range_ (tests/bench/angle_bench.py's rig)."""
    b = 2 * range_ * np.tan(np.radians(angle_deg) / 2)
    K = np.array([[600.0, 0, 500], [0, 600, 500], [0, 0, 1]])
    Ps = []
    for x in np.linspace(-b / 2, b / 2, n):
        C = np.array([x, 0.0, -range_])
        z = -C / np.linalg.norm(C)
        xa = np.cross((0, 1, 0), z)
        xa /= np.linalg.norm(xa)
        R = np.vstack([xa, np.cross(z, xa), z])
        Ps.append(K @ np.hstack([R, -R @ C.reshape(3, 1)]))
    return Ps


def test_angle_deg_is_the_largest_angle_between_the_rays(rng):
    # Issue 21, point 4: numpy's angle between the rays from each camera's
    # centre (its null vector) to the returned point.
    Ps, draw = ring_rig(6, rng)
    X = draw(40)
    xs = noisy_views(Ps, X, 1.0, rng)
    xs[2][::3] = np.nan
    res = optri.triangulate(Ps, xs)
    C = [np.linalg.svd(P)[2][-1] for P in Ps]
    C = [c[:3] / c[3] for c in C]
    for i in range(len(X)):
        rays = [res.points[i] - C[k] for k in range(6) if res.views[i] >> k & 1]
        want = max(np.degrees(np.arctan2(np.linalg.norm(np.cross(a, b)), a @ b))
                   for j, a in enumerate(rays) for b in rays[j + 1:])
        assert abs(res.angle_deg[i] - want) <= 1e-9 * want
    # The cv2-style faces go through the same batch; a bad point has NaN.
    xs[0][5] = (np.nan, 1.0)
    assert np.isnan(optri.triangulate(Ps, xs).angle_deg[5])


@pytest.mark.parametrize("n", [2, 4])
def test_covariance_matches_the_monte_carlo_spread_at_wide_angles_only(n, rng):
    # The covariance is first order: against the spread of 4000 noisy draws
    # (sigma 1 px, range 5) it holds at 5 degrees and underestimates it
    # by far more than 2x at 0.23 degrees (a 0.02 baseline), where every
    # point is still ok -- the README's table (tests/bench/angle_bench.py).
    for angle, honest in ((5.0, True), (0.23, False)):
        Ps = _line_rig(n, angle)
        draws = 4000
        xs = [project(P, np.zeros((1, 3)))[0] + rng.normal(0, 1.0, (draws, 2)) for P in Ps]
        res = optri.triangulate(Ps, xs, covariance=True, sigma=1.0)
        assert (res.status == Status.OK).all()
        np.testing.assert_allclose(np.median(res.angle_deg), angle, rtol=0.05)
        e = res.points
        ratio = np.trace(e.T @ e / draws) / np.trace(kcr(Ps, np.zeros((1, 3)), 1.0)[0])
        q = np.einsum("ni,nij,nj->n", e, np.linalg.inv(res.covariance), e)
        outside = np.mean(q > 7.814727903251178)
        if honest:
            assert 0.9 < ratio < 1.1 and abs(outside - 0.05) < 0.012, (ratio, outside)
        else:
            assert ratio > 2 and outside > 0.1, (ratio, outside)


def test_min_angle_flags_ok_points_whose_rays_meet_below_it(rng):
    # Issue 21, point 4: the opt-in flag, COLMAP's min_tri_angle; the same
    # points otherwise, and the core's rule in the message.
    Ps = _line_rig(3, 0.5)
    xs = [project(P, np.zeros((1, 3)))[0] + rng.normal(0, 1.0, (200, 2)) for P in Ps]
    plain = optri.triangulate(Ps, xs)
    flagged = optri.triangulate(Ps, xs, min_angle=2.0)
    ok = plain.status == Status.OK
    assert ok.all()
    assert (flagged.status[plain.angle_deg < 2.0] == Status.SMALL_ANGLE).all()
    assert Status(6).description == "small_angle"
    np.testing.assert_array_equal(flagged.points, plain.points)
    assert (optri.triangulate(Ps, xs, min_angle=0.01).status == Status.OK).all()
    for bad in (-1.0, 181.0, np.nan):
        with pytest.raises(ValueError, match=r"min_angle must be from 0 to 180 degrees"):
            optri.triangulate(Ps, xs, min_angle=bad)
