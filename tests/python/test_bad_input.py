"""Bad input raises ValueError or TypeError naming the problem; nothing crashes.

A crash (segfault, abort) in the C layer would take the pytest process down
and fail the run, so every test here is also a no-crash test.
"""

import itertools

import numpy as np
import pytest

import optri
from optri import _core
from scenegen import fundamental_cv, project, three_view_rig, two_view_rig


@pytest.fixture
def pair(rng):
    P1, P2, draw = two_view_rig("convergent", rng)
    X = draw(8)
    return P1, P2, project(P1, X).T.copy(), project(P2, X).T.copy()


def test_an_nx2_array_is_refused_where_cv2_would_misread_it(pair):
    P1, P2, a, b = pair
    with pytest.raises(ValueError, match=r"projPoints1 has shape \(8, 2\), an \(N, 2\) array.*"
                                         r"projPoints1\.T"):
        optri.triangulatePoints(P1, P2, a.T, b)
    with pytest.raises(ValueError, match=r"projPoints2 has shape \(8, 2\)"):
        optri.triangulatePoints(P1, P2, a, b.T.copy())


@pytest.mark.parametrize("dtype", [np.int32, np.int64, np.uint8, np.float16])
def test_integer_and_half_points_are_refused_with_their_dtype_named(pair, dtype):
    P1, P2, a, b = pair
    msg = rf"projPoints1: dtype {np.dtype(dtype)}.*float32 or float64"
    with pytest.raises(ValueError, match=msg):
        optri.triangulatePoints(P1, P2, a.astype(dtype), b.astype(dtype))


def test_mixed_point_dtypes_are_refused_naming_both(pair):
    P1, P2, a, b = pair
    with pytest.raises(ValueError, match=r"projPoints1 is float32 but projPoints2 is float64"):
        optri.triangulatePoints(P1, P2, a.astype(np.float32), b)
    F = fundamental_cv(P1, P2)
    with pytest.raises(ValueError, match=r"points1 is float64 but points2 is float32"):
        optri.correctMatches(F, a.T.reshape(1, -1, 2), b.T.reshape(1, -1, 2).astype(np.float32))


@pytest.mark.parametrize("shape", [(3, 8), (8,), (16,), (2, 4, 2), (8, 2, 1), (1, 8, 3), ()])
def test_other_point_shapes_are_refused_with_the_accepted_forms_listed(pair, shape):
    P1, P2, a, b = pair
    bad = np.zeros(shape)
    with pytest.raises(ValueError, match=r"projPoints1 has shape .*(\(2, N\)|misread)"):
        optri.triangulatePoints(P1, P2, bad, b)


def test_point_counts_must_agree(pair):
    P1, P2, a, b = pair
    with pytest.raises(ValueError, match=r"projPoints1 has 8 points but projPoints2 has 7"):
        optri.triangulatePoints(P1, P2, a, b[:, :7])


def test_camera_matrices_are_checked_by_name(pair):
    P1, P2, a, b = pair
    msg = r"projMatr1: expected a 3x4 projection matrix, got shape \(3, 3\)"
    with pytest.raises(ValueError, match=msg):
        optri.triangulatePoints(P1[:, :3], P2, a, b)
    bad = P2.copy()
    bad[1, 2] = np.nan
    with pytest.raises(ValueError, match=r"projMatr2 holds NaN or Inf"):
        optri.triangulatePoints(P1, bad, a, b)
    rank2 = P1.copy()
    rank2[2] = rank2[0] + rank2[1]
    with pytest.raises(ValueError, match=r"projMatr1 is not a camera matrix: its rank is below 3"):
        optri.triangulatePoints(rank2, P2, a, b)
    with pytest.raises(ValueError, match=r"projMatr1 is not a camera"):
        optri.triangulatePoints(np.zeros((3, 4)), P2, a, b)


@pytest.mark.parametrize("bad", [np.zeros((3, 4), complex), np.array([["a"] * 4] * 3),
                                 None, np.zeros((3, 4), bool), object()])
def test_non_numeric_cameras_raise_type_error(pair, bad):
    P1, P2, a, b = pair
    with pytest.raises(TypeError, match=r"projMatr1: dtype .* is not a real number type"):
        optri.triangulatePoints(bad, P2, a, b)


@pytest.mark.parametrize("bad", [np.zeros((2, 8), complex), np.array([["1"] * 8] * 2), None])
def test_non_numeric_points_raise_type_error(pair, bad):
    P1, P2, a, b = pair
    with pytest.raises(TypeError, match=r"projPoints1: dtype"):
        optri.triangulatePoints(P1, P2, bad, b)


def test_ragged_lists_raise_value_error(pair):
    P1, P2, a, b = pair
    with pytest.raises(ValueError, match=r"projPoints1: cannot be read as a numeric array"):
        optri.triangulatePoints(P1, P2, [[1.0, 2.0], [3.0]], b)


def test_wrong_output_argument_is_refused(pair):
    P1, P2, a, b = pair
    with pytest.raises(ValueError, match=r"points4D: expected an array of shape \(4, 8\)"):
        optri.triangulatePoints(P1, P2, a, b, np.zeros((4, 8), np.float32))


def test_correct_matches_checks_f_and_point_forms(pair):
    P1, P2, a, b = pair
    F = fundamental_cv(P1, P2)
    m1, m2 = a.T.reshape(1, -1, 2), b.T.reshape(1, -1, 2)
    msg = r"F: expected a 3x3 fundamental matrix, got shape \(3, 4\)"
    with pytest.raises(ValueError, match=msg):
        optri.correctMatches(np.zeros((3, 4)), m1, m2)
    with pytest.raises(ValueError, match=r"F holds NaN or Inf"):
        optri.correctMatches(np.full((3, 3), np.inf), m1, m2)
    with pytest.raises(ValueError, match=r"F has rank below 2"):
        optri.correctMatches(np.zeros((3, 3)), m1, m2)
    with pytest.raises(ValueError, match=r"F has rank below 2"):
        optri.correctMatches(np.outer([1.0, 2, 3], [3.0, 1, 2]), m1, m2)
    with pytest.raises(ValueError, match=r"points1 has shape \(8, 2\): correctMatches takes"):
        optri.correctMatches(F, a.T, m2)
    with pytest.raises(ValueError, match=r"points2 has shape \(2, 8\)"):
        optri.correctMatches(F, m1, b)
    with pytest.raises(ValueError, match=r"points1: dtype int64"):
        optri.correctMatches(F, m1.astype(np.int64), m2.astype(np.int64))
    with pytest.raises(ValueError, match=r"points1 has 8 points but points2 has 3"):
        optri.correctMatches(F, m1, m2[:, :3])
    with pytest.raises(TypeError, match=r"F: dtype complex128"):
        optri.correctMatches(F.astype(complex), m1, m2)


def test_triangulate_checks_its_arguments_by_name(rng):
    Ps, draw = three_view_rig(rng)
    xs = [project(P, draw(4)) for P in Ps]
    cases = [
        (dict(Ps=Ps[:1], points=xs[:1]), ValueError,
         rf"Ps: 1 cameras; a rig holds 2 to {optri.MAX_VIEWS}"),
        (dict(Ps=[], points=[]), ValueError, rf"Ps: 0 cameras; a rig holds 2 to {optri.MAX_VIEWS}"),
        (dict(Ps=Ps * (optri.MAX_VIEWS // 3 + 1), points=xs * (optri.MAX_VIEWS // 3 + 1)),
         ValueError, rf"Ps: {3 * (optri.MAX_VIEWS // 3 + 1)} cameras"),
        (dict(Ps=Ps, points=xs[:2]), ValueError, r"points: 2 views for 3 cameras"),
        (dict(Ps=Ps, points=[xs[0], xs[1][:3], xs[2]]), ValueError,
         r"points\[1\]: 3 points, but points\[0\] has 4"),
        (dict(Ps=Ps, points=[xs[0], xs[1].T, xs[2]]), ValueError,
         r"points\[1\]: expected shape \(N, 2\), got \(2, 4\)"),
        (dict(Ps=[Ps[0], Ps[1][:2], Ps[2]], points=xs), ValueError, r"Ps\[1\]: expected a 3x4"),
        # Every option out of range names itself with the core's rule.
        (dict(Ps=Ps, points=xs, method="fast"), ValueError,
         r"^method must be optimal or linear, got 'fast'$"),
        (dict(Ps=Ps, points=xs, method=0), ValueError, r"^method must be optimal or linear"),
        (dict(Ps=Ps, points=xs, solver="qr"), ValueError,
         r"^solver must be fast, paper or normal, got 'qr'$"),
        (dict(Ps=Ps, points=xs, f0=0.0), ValueError,
         r"^f0 must be from 1e-6 to 1e9 \(about the image size in pixels\), got 0\.0$"),
        (dict(Ps=Ps, points=xs, f0=-600), ValueError, r"^f0 must be from 1e-6 to 1e9 .*, got -600"),
        (dict(Ps=Ps, points=xs, f0=np.nan), ValueError, r"^f0 must be from 1e-6 to 1e9 .*, got nan$"),
        # Outside the documented range: refused by name, where 1e15 and 1e-9
        # used to make valid cameras "rank-deficient" (issue 11.5).
        (dict(Ps=Ps, points=xs, f0=1e15), ValueError, r"^f0 must be from 1e-6 to 1e9 .*, got 1000000000000000\.0$"),
        (dict(Ps=Ps, points=xs, f0=1e-9), ValueError, r"^f0 must be from 1e-6 to 1e9 .*, got 1e-09$"),
        (dict(Ps=Ps, points=xs, f0="600"), TypeError, r"f0 must be a number"),
        (dict(Ps=Ps, points=xs, max_iterations=0), ValueError,
         r"^max_iterations must be a whole number from 1 to 100000, got 0$"),
        (dict(Ps=Ps, points=xs, max_iterations=100_001), ValueError,
         r"^max_iterations must be a whole number from 1 to 100000, got 100001$"),
        # Beyond a C int: the same ValueError, not OverflowError (issue 11.7).
        (dict(Ps=Ps, points=xs, max_iterations=2**40), ValueError,
         r"^max_iterations must be a whole number from 1 to 100000, got 1099511627776$"),
        (dict(Ps=Ps, points=xs, max_iterations=-2**70), ValueError, r"^max_iterations must be"),
        (dict(Ps=Ps, points=xs, max_iterations=3.0), TypeError, r"max_iterations must be an int"),
        (dict(Ps=Ps, points=xs, tol=-1.0), ValueError, r"^tol must be finite and >= 0, got -1\.0$"),
        (dict(Ps=Ps, points=xs, tol=np.inf), ValueError, r"^tol must be finite and >= 0, got inf$"),
        (dict(Ps=Ps, points=xs, threads=-1), ValueError,
         r"^threads must be a whole number from 0 to 64 \(0: one per CPU\), got -1$"),
        (dict(Ps=Ps, points=xs, threads=65), ValueError, r"^threads must be a whole number"),
        (dict(Ps=Ps, points=xs, threads=2**64), ValueError, r"^threads must be a whole number"),
        (dict(Ps=Ps, points=xs, threads=True), TypeError, r"threads must be an int"),
        (dict(Ps=Ps, points=[x.astype(complex) for x in xs]), TypeError,
         r"points\[0\]: dtype complex128"),
        (dict(Ps=5, points=xs), TypeError, r"Ps: expected a sequence of per-view arrays"),
        (dict(Ps=np.zeros((3, 4)), points=xs), ValueError, r"Ps: expected .* 3-D array"),
    ]
    for kwargs, exc, msg in cases:
        with pytest.raises(exc, match=msg):
            optri.triangulate(**kwargs)
    P_nan = [P.copy() for P in Ps]
    P_nan[2][0, 0] = np.inf
    with pytest.raises(ValueError, match=r"Ps\[2\] holds NaN or Inf"):
        optri.triangulate(P_nan, xs)


def test_the_c_layer_checks_shapes_and_types_itself():
    good_P = np.stack([np.eye(3, 4), np.eye(3, 4) + 0.1])
    good_x = np.zeros((5, 2, 2))
    args = dict(method=0, f0=600.0, solver=0, max_iterations=50, tol=1e-12, threads=1)
    cases = [
        (np.eye(3, 4), good_x, ValueError, r"Ps: expected a 3-D array, got 2-D"),
        (np.zeros((2, 4, 3)), good_x, ValueError, r"Ps: expected shape \(V, 3, 4\)"),
        (np.zeros((1, 3, 4)), good_x, ValueError, r"Ps: 1 cameras"),
        (good_P, np.zeros((5, 3, 2)), ValueError, r"x: expected shape \(N, 2, 2\)"),
        (good_P, np.zeros((5, 2)), ValueError, r"x: expected a 3-D array"),
        (good_P.astype(complex), good_x, TypeError, r"Ps: dtype complex128 is not a real"),
        (good_P, np.array([["x"]]), TypeError, r"x: dtype <U1 is not a real number type"),
        (good_P, None, TypeError, r"x: dtype object"),
    ]
    for P, x, exc, msg in cases:
        with pytest.raises(exc, match=msg):
            _core.triangulate(P, x, **args)
    with pytest.raises(ValueError, match=r"method must be optimal or linear, got 7"):
        _core.triangulate(good_P, good_x, **dict(args, method=7))
    with pytest.raises(ValueError, match=r"solver must be fast, paper or normal, got -1"):
        _core.triangulate(good_P, good_x, **dict(args, solver=-1))
    with pytest.raises(TypeError, match=r"names must be a sequence of str"):
        _core.triangulate(np.stack([good_P[0], np.zeros((3, 4))]), good_x, **args, names=[1, 2])
    # Non-contiguous, byte-swapped and integer inputs are converted, not misread.
    x = np.arange(40, dtype=float).reshape(5, 2, 2, 2)[..., 0]
    ref = _core.triangulate(good_P, np.ascontiguousarray(x), **args)[0]
    for variant in (x, x.astype(">f8"), x.astype(np.int64), x.astype(np.float32)):
        np.testing.assert_array_equal(_core.triangulate(good_P, variant, **args)[0], ref)


DTYPES = [np.bool_, np.int8, np.uint16, np.int32, np.int64, np.uint64, np.float16, np.float32,
          np.float64, np.longdouble, np.complex64, np.complex128, object, "U3", "datetime64[s]"]
SHAPES = [(), (0,), (2,), (2, 0), (0, 2), (2, 5), (5, 2), (2, 2), (1, 5, 2), (5, 1, 2),
          (0, 1, 2), (1, 0, 2), (3, 3, 2), (5, 2, 1), (2, 5, 2, 1)]


def _make(shape, dtype, rng):
    a = rng.normal(500, 100, shape) if shape else np.array(500.0)
    if np.dtype(dtype).kind == "M":
        return a.astype(np.int64).astype(dtype)
    if np.dtype(dtype).kind in "OU":
        return a.astype(str).astype(dtype)
    return a.astype(dtype)


def test_no_dtype_shape_or_layout_crashes_any_function(rng):
    """Every combination either returns or raises ValueError/TypeError."""
    P1, P2, _ = two_view_rig("convergent", rng)
    F = fundamental_cv(P1, P2)
    calls = {
        "triangulatePoints": lambda a, b: optri.triangulatePoints(P1, P2, a, b),
        "correctMatches": lambda a, b: optri.correctMatches(F, a, b),
        "triangulate": lambda a, b: optri.triangulate([P1, P2], [a, b]),
        "triangulate3": lambda a, b: optri.triangulate([P1, P2, P1 + 1.0], [a, b, a]),
    }
    outcomes = {"ok": 0, "ValueError": 0, "TypeError": 0}
    for (name, call), dtype, shape in itertools.product(calls.items(), DTYPES, SHAPES):
        a = _make(shape, dtype, rng)
        layouts = [a]
        if a.ndim >= 2:
            layouts.append(np.asfortranarray(a))
            layouts.append(np.repeat(a, 2, axis=-1)[..., ::2])  # strided view
        for arr in layouts:
            try:
                call(arr, arr.copy())
                outcomes["ok"] += 1
            except (ValueError, TypeError) as e:
                assert str(e), f"{name} {dtype} {shape}: empty message"
                outcomes[type(e).__name__] += 1
    # Each kind of outcome happened: the sweep reached the C layer and the checks.
    assert all(n > 0 for n in outcomes.values()), outcomes


@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf, 1e308, -1e308, 0.0, 1e-300])
def test_extreme_values_give_nan_or_numbers_never_a_crash(pair, value):
    P1, P2, a, b = pair
    a = a.copy()
    a[:, 3] = value
    h = optri.triangulatePoints(P1, P2, a, b)
    assert h.shape == (4, 8)
    res = optri.triangulate([P1, P2], [a.T, b.T])
    if np.isnan(value):
        # A NaN pair marks a view the point lacks: one view is left.
        assert res.status[3] == optri.Status.ERR_SIZE and np.isnan(h[:3, 3]).all()
    elif not np.isfinite(value):
        assert res.status[3] == optri.Status.ERR_NONFINITE and np.isnan(h[:3, 3]).all()
    keep = [0, 1, 2, 4, 5, 6, 7]
    assert (res.status[keep] == optri.Status.OK).all()


def test_empty_input_gives_empty_output_everywhere(pair):
    P1, P2, _, _ = pair
    F = fundamental_cv(P1, P2)
    assert optri.triangulatePoints(P1, P2, np.zeros((2, 0)), np.zeros((2, 0))).shape == (4, 0)
    assert optri.triangulatePoints(P1, P2, np.zeros((0, 1, 2)), np.zeros((1, 0, 2))).shape == (4, 0)
    n1, n2 = optri.correctMatches(F, np.zeros((1, 0, 2)), np.zeros((0, 1, 2)))
    assert n1.shape == (1, 0, 2) and n2.shape == (0, 1, 2)
    res = optri.triangulate([P1, P2], [np.zeros((0, 2)), np.zeros((0, 2))])
    assert res.points.shape == (0, 3) and len(res.corrected) == 2
