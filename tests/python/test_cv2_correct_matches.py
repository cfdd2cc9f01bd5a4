"""optri.correctMatches against cv2.correctMatches (Hartley-Sturm).

lib/doc/math.md: cv2.correctMatches loses precision on raw pixel coordinates, and is
exact when the points are divided by f0 (and F multiplied accordingly).  So
the oracle for the corrected points is cv2 on f0-normalised data; the raw-pixel
cv2 call is what a user gets, and optri must never do worse than it.
"""

import cv2
import numpy as np
import pytest

import optri
from scenegen import fundamental_cv, project, two_view_rig

F0 = 600.0
D = np.diag([F0, F0, 1.0])
FORMS = {
    "1xNx2": lambda x: x.reshape(1, -1, 2).copy(),
    "Nx1x2": lambda x: x.reshape(-1, 1, 2).copy(),
}
GEOMETRIES = ["convergent", "rectified", "forward", "general"]


def cv2_normalised(F, x1, x2):
    """cv2.correctMatches on f0-normalised points: the accurate oracle."""
    Fn = D @ F @ D
    a, b = cv2.correctMatches(Fn, (x1 / F0).reshape(1, -1, 2), (x2 / F0).reshape(1, -1, 2))
    return a.reshape(-1, 2) * F0, b.reshape(-1, 2) * F0


def sq_dist(a, b):
    return ((np.asarray(a, float).reshape(-1, 2) - np.asarray(b, float).reshape(-1, 2)) ** 2).sum(1)


def epipolar_residual(F, a, b):
    """|x2^T F x1| for f0-normalised points with F normalised accordingly."""
    Fn = D @ F @ D
    Fn /= np.linalg.norm(Fn)
    h1 = np.hstack([a.reshape(-1, 2) / F0, np.ones((a.size // 2, 1))])
    h2 = np.hstack([b.reshape(-1, 2) / F0, np.ones((b.size // 2, 1))])
    return np.abs(np.einsum("ni,ij,nj->n", h2, Fn, h1))


@pytest.mark.parametrize("form", FORMS)
@pytest.mark.parametrize("dtype", [np.float32, np.float64])
@pytest.mark.parametrize("geometry", GEOMETRIES)
def test_noise_free_matches_come_back_unchanged_in_cv2_shape_and_dtype(form, dtype, geometry, rng):
    P1, P2, draw = two_view_rig(geometry, rng)
    X = draw(60)
    F = fundamental_cv(P1, P2)
    a = FORMS[form](project(P1, X)).astype(dtype)
    b = FORMS[form](project(P2, X)).astype(dtype)
    n1, n2 = optri.correctMatches(F, a, b)
    c1, c2 = cv2.correctMatches(F, a, b)
    assert n1.shape == c1.shape == a.shape and n2.shape == c2.shape == b.shape
    assert n1.dtype == c1.dtype == dtype and n2.dtype == c2.dtype == dtype
    # float32 data are consistent only to their rounding (~3e-5 px), which
    # the correction then removes: it moves points by about that much.
    tol = 1e-7 if dtype == np.float64 else 1e-3
    np.testing.assert_allclose(n1, a, atol=tol)
    np.testing.assert_allclose(n2, b, atol=tol)
    np.testing.assert_allclose(n1, c1, atol=10 * tol)
    np.testing.assert_allclose(n2, c2, atol=10 * tol)


@pytest.mark.parametrize("geometry", GEOMETRIES)
@pytest.mark.parametrize("sigma", [0.5, 2.0, 6.0])
@pytest.mark.parametrize("form", FORMS)
def test_noisy_matches_equal_the_exact_hartley_sturm_optimum(geometry, sigma, form, rng):
    P1, P2, draw = two_view_rig(geometry, rng)
    X = draw(300)
    F = fundamental_cv(P1, P2)
    x1 = project(P1, X) + rng.normal(0, sigma, (300, 2))
    x2 = project(P2, X) + rng.normal(0, sigma, (300, 2))
    n1, n2 = optri.correctMatches(F, FORMS[form](x1), FORMS[form](x2))
    o1, o2 = cv2_normalised(F, x1, x2)
    np.testing.assert_allclose(n1.reshape(-1, 2), o1, atol=1e-6)
    np.testing.assert_allclose(n2.reshape(-1, 2), o2, atol=1e-6)
    assert epipolar_residual(F, n1, n2).max() < 1e-12


@pytest.mark.parametrize("geometry", GEOMETRIES)
@pytest.mark.parametrize("sigma", [0.5, 3.0])
def test_noisy_correction_error_is_never_above_cv2_on_pixels(geometry, sigma, rng):
    P1, P2, draw = two_view_rig(geometry, rng)
    X = draw(300)
    F = fundamental_cv(P1, P2)
    x1 = (project(P1, X) + rng.normal(0, sigma, (300, 2))).reshape(1, -1, 2)
    x2 = (project(P2, X) + rng.normal(0, sigma, (300, 2))).reshape(1, -1, 2)
    n1, n2 = optri.correctMatches(F, x1, x2)
    c1, c2 = cv2.correctMatches(F, x1, x2)
    e_ours = sq_dist(n1, x1) + sq_dist(n2, x2)
    e_cv2 = sq_dist(c1, x1) + sq_dist(c2, x2)
    # cv2's answer is only near the epipolar variety (it loses digits on raw
    # pixels); a lower distance than the optimum it may buy by violating the
    # constraint, so compare constraint-satisfying solutions: ours is exact.
    assert epipolar_residual(F, n1, n2).max() < 1e-12
    assert np.all(e_ours <= e_cv2 * (1 + 1e-6) + 1e-9), np.max(e_ours - e_cv2)


def test_float32_matches_are_corrected_and_returned_as_float32(rng):
    P1, P2, draw = two_view_rig("general", rng)
    X = draw(100)
    F = fundamental_cv(P1, P2)
    x1 = (project(P1, X) + rng.normal(0, 1, (100, 2))).astype(np.float32)
    x2 = (project(P2, X) + rng.normal(0, 1, (100, 2))).astype(np.float32)
    n1, n2 = optri.correctMatches(F, x1.reshape(1, -1, 2), x2.reshape(1, -1, 2))
    assert n1.dtype == n2.dtype == np.float32
    o1, o2 = cv2_normalised(F, x1.astype(float), x2.astype(float))
    np.testing.assert_allclose(n1.reshape(-1, 2), o1, atol=1e-3)
    np.testing.assert_allclose(n2.reshape(-1, 2), o2, atol=1e-3)


def test_scale_and_sign_of_f_do_not_matter(rng):
    P1, P2, draw = two_view_rig("convergent", rng)
    X = draw(50)
    F = fundamental_cv(P1, P2)
    x1 = (project(P1, X) + rng.normal(0, 1, (50, 2))).reshape(1, -1, 2)
    x2 = (project(P2, X) + rng.normal(0, 1, (50, 2))).reshape(1, -1, 2)
    ref = optri.correctMatches(F, x1, x2)
    for s in (-1.0, 1e-6, 3e5):
        got = optri.correctMatches(s * F, x1, x2)
        np.testing.assert_allclose(got[0], ref[0], atol=1e-8)
        np.testing.assert_allclose(got[1], ref[1], atol=1e-8)


def test_rank_three_f_is_used_through_its_closest_rank_two_matrix(rng):
    P1, P2, draw = two_view_rig("general", rng)
    X = draw(50)
    F = fundamental_cv(P1, P2)
    Fn = D @ F @ D
    U, s, Vt = np.linalg.svd(Fn)
    noisy_n = Fn + 1e-3 * s[0] * rng.normal(size=(3, 3))  # full rank, in normalised units
    U, s, Vt = np.linalg.svd(noisy_n)
    rank2_n = U @ np.diag([s[0], s[1], 0.0]) @ Vt
    Dinv = np.linalg.inv(D)
    x1 = (project(P1, X) + rng.normal(0, 1, (50, 2))).reshape(1, -1, 2)
    x2 = (project(P2, X) + rng.normal(0, 1, (50, 2))).reshape(1, -1, 2)
    n1, n2 = optri.correctMatches(Dinv @ noisy_n @ Dinv, x1, x2)
    o1, o2 = cv2_normalised(Dinv @ rank2_n @ Dinv, x1.reshape(-1, 2), x2.reshape(-1, 2))
    np.testing.assert_allclose(n1.reshape(-1, 2), o1, atol=1e-6)
    np.testing.assert_allclose(n2.reshape(-1, 2), o2, atol=1e-6)


def test_output_arguments_are_filled_and_returned(rng):
    P1, P2, draw = two_view_rig("convergent", rng)
    X = draw(5)
    F = fundamental_cv(P1, P2)
    a, b = project(P1, X).reshape(1, -1, 2), project(P2, X).reshape(1, -1, 2)
    o1, o2 = np.zeros_like(a), np.zeros_like(b)
    r1, r2 = optri.correctMatches(F, a, b, o1, o2)
    assert r1 is o1 and r2 is o2
    np.testing.assert_allclose(o1, a, atol=1e-7)


def test_empty_matches_give_empty_outputs_like_cv2(rng):
    P1, P2, _ = two_view_rig("convergent", rng)
    F = fundamental_cv(P1, P2)
    e = np.zeros((1, 0, 2))
    n1, n2 = optri.correctMatches(F, e, e)
    c1, c2 = cv2.correctMatches(F, e, e)
    assert n1.shape == c1.shape and n1.dtype == c1.dtype


def test_a_nan_match_gives_nan_and_leaves_the_others_alone(rng):
    P1, P2, draw = two_view_rig("convergent", rng)
    X = draw(6)
    F = fundamental_cv(P1, P2)
    x1 = project(P1, X) + rng.normal(0, 1, (6, 2))
    x2 = project(P2, X) + rng.normal(0, 1, (6, 2))
    ref1, ref2 = optri.correctMatches(F, x1.reshape(1, -1, 2), x2.reshape(1, -1, 2))
    x1[2, 0] = np.nan
    n1, n2 = optri.correctMatches(F, x1.reshape(1, -1, 2), x2.reshape(1, -1, 2))
    assert np.isnan(n1[0, 2]).all() and np.isnan(n2[0, 2]).all()
    keep = [0, 1, 3, 4, 5]
    np.testing.assert_array_equal(n1[0, keep], ref1[0, keep])
    np.testing.assert_array_equal(n2[0, keep], ref2[0, keep])


def _epipoles(F):
    """(e1, e2): F e1 = 0 in image 1 and e2^T F = 0 in image 2, by numpy's SVD."""
    u, _, vt = np.linalg.svd(F)
    return vt[2, :2] / vt[2, 2], u[:2, 2] / u[2, 2]


# "convergent" and "rectified" have an epipole at infinity: no match is on it.
@pytest.mark.parametrize("geometry", ["forward", "general"])
@pytest.mark.parametrize("estimated", [False, True])
def test_a_match_on_its_epipole_is_returned_unchanged(geometry, estimated, rng):
    # x2^T F x1 = 0 holds for any x2 when x1 is on its epipole (and the other
    # way round): the optimal correction is the input itself, E = 0.  optri
    # used to move the other point (E of 4 .. 2500 px^2) and to give NaN with
    # both points on their epipoles.  F from the cameras, or estimated by
    # cv2.findFundamentalMat from exact matches.
    P1, P2, draw = two_view_rig(geometry, rng)
    F = fundamental_cv(P1, P2)
    if estimated:
        X = draw(40)
        F, _ = cv2.findFundamentalMat(project(P1, X), project(P2, X), cv2.FM_8POINT)
    e1, e2 = _epipoles(F)
    assert np.abs(np.concatenate([e1, e2])).max() < 1e5, (e1, e2)
    n = 20
    free1 = rng.uniform(0, 1000, (n, 2))
    free2 = rng.uniform(0, 1000, (n, 2))
    for a, b in [(np.tile(e1, (n, 1)), free2), (free1, np.tile(e2, (n, 1))),
                 (np.tile(e1, (n, 1)), np.tile(e2, (n, 1)))]:
        n1, n2 = optri.correctMatches(F, a.reshape(1, -1, 2), b.reshape(1, -1, 2))
        assert np.isfinite(n1).all() and np.isfinite(n2).all()
        np.testing.assert_allclose(n1.reshape(-1, 2), a, rtol=0, atol=1e-9)
        np.testing.assert_allclose(n2.reshape(-1, 2), b, rtol=0, atol=1e-9)


def test_a_match_next_to_its_epipole_moves_only_its_own_point(rng):
    # Within d px of the epipole the optimum moves that point by at most d
    # (plus the 1e-10 px or so to which an F and its epipole agree when they
    # are computed in different ways), and the other one by about
    # d^2 / (its distance to its epipole): it used to move the other one by
    # pixels within 1e-9 px of the epipole.
    P1, P2, _ = two_view_rig("forward", rng)
    F = fundamental_cv(P1, P2)
    e1, e2 = _epipoles(F)
    for d in 10.0 ** np.arange(-12, -2):
        ang = rng.uniform(0, 2 * np.pi, 20)
        a = e1 + d * np.stack([np.cos(ang), np.sin(ang)], axis=1)
        b = rng.uniform(0, 1000, (20, 2))
        n1, n2 = optri.correctMatches(F, a.reshape(1, -1, 2), b.reshape(1, -1, 2))
        moved1 = np.linalg.norm(n1.reshape(-1, 2) - a, axis=1)
        moved2 = np.linalg.norm(n2.reshape(-1, 2) - b, axis=1)
        u2 = np.linalg.norm(b - e2, axis=1)
        assert (moved1 <= d + 1e-9).all(), (d, moved1.max())
        assert (moved2 <= 10 * d * d / u2 + 3e-12).all(), (d, moved2.max())
