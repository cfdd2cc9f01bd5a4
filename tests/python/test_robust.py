"""optri.triangulate(..., robust=...): the wrong view found, left out, named.

The oracle is the core's own answer for the views that agree, reached by
another road: the same points with the wrong view marked missing (a NaN
pair) and no rule.  The robust answer must be that answer exactly, with
``views`` and ``rejected`` naming the views; a point with no wrong view must
be today's answer exactly.
"""

import numpy as np
import pytest

import optri
from optri import Status
from scenegen import camera, project, rotation


def six_view_rig():
    Ps = [camera(rotation((0.1 * k, 0.25 * (k - 2.5), 0.02 * k)),
                 (1.2 * np.cos(k), 0.8 * np.sin(k), -0.3 * k)) for k in range(6)]
    return Ps


def scene(rng, n=60, wrong=2, off=80.0):
    Ps = six_view_rig()
    X = rng.uniform((-1, -1, 5), (1, 1, 8), (n, 3))
    xs = [project(P, X) + rng.normal(0, 1.0, (n, 2)) for P in Ps]
    bad = np.arange(n) % 2 == 1
    a = rng.uniform(0, 2 * np.pi, bad.sum())
    xs[wrong][bad] += off * np.stack([np.cos(a), np.sin(a)], axis=1)
    return Ps, xs, bad


@pytest.mark.parametrize("rule", [{"robust": 5.0}, {"robust_sigma": 1.0},
                                  {"robust_sigma": 1.0, "confidence": 0.9999, "max_rejected": 1}])
def test_the_wrong_view_is_left_out_and_named(rule, rng):
    Ps, xs, bad = scene(rng)
    res = optri.triangulate(Ps, xs, **rule)
    plain = optri.triangulate(Ps, xs)
    missing = [x.copy() for x in xs]
    missing[2][bad] = np.nan
    left = optri.triangulate(Ps, missing)
    assert res.rejected.dtype == np.uint32 and res.views.dtype == np.uint32
    assert (res.status[bad] == Status.VIEWS_LEFT_OUT).all()
    assert (res.rejected[bad] == 4).all() and (res.views[bad] == 59).all()
    np.testing.assert_array_equal(res.points[bad], left.points[bad])
    np.testing.assert_array_equal(res.err_px2[bad], left.err_px2[bad])
    assert np.isnan(res.corrected[2][bad]).all()
    good = ~bad
    np.testing.assert_array_equal(res.status[good], plain.status[good])
    np.testing.assert_array_equal(res.points[good], plain.points[good])
    assert (res.rejected[good] == 0).all() and (res.views[good] == 63).all()


def test_two_views_that_disagree_are_flagged_not_attributed(rng):
    Ps = six_view_rig()[:2]
    X = rng.uniform((-1, -1, 5), (1, 1, 8), (20, 3))
    xs = [project(P, X) for P in Ps]
    xs[1] = xs[1] + np.array([0.0, 120.0])
    res = optri.triangulate(Ps, xs, robust_sigma=1.0)
    plain = optri.triangulate(Ps, xs)
    flagged = res.status == Status.NO_INLIERS
    assert flagged.sum() >= 15  # (a push along an epipolar line shows no error)
    assert (res.rejected == 0).all() and (res.views == 3).all()
    np.testing.assert_array_equal(res.points, plain.points)


def test_without_a_rule_nothing_is_rejected(rng):
    Ps, xs, _ = scene(rng)
    res = optri.triangulate(Ps, xs)
    assert (res.rejected == 0).all()
    assert not (res.status == Status.VIEWS_LEFT_OUT).any()


@pytest.mark.parametrize("kwargs, message", [
    ({"robust": 0.0}, "robust must be finite and > 0"),
    ({"robust_sigma": -1.0}, "robust_sigma must be finite and > 0"),
    ({"robust_sigma": 1.0, "confidence": 1.0}, "confidence must be above 0 and below 1"),
    ({"robust": 2.0, "max_rejected": -1}, "max_rejected must be a whole number"),
    ({"robust": 2.0, "robust_sigma": 1.0}, "one of robust and robust_sigma"),
    ({"confidence": 0.9}, "need robust or robust_sigma"),
])
def test_bad_rules_name_the_option(kwargs, message, rng):
    Ps, xs, _ = scene(rng, n=3)
    with pytest.raises(ValueError, match=message):
        optri.triangulate(Ps, xs, **kwargs)


def test_the_new_statuses_have_the_core_words():
    assert Status.VIEWS_LEFT_OUT.description == "views_left_out"
    assert Status.NO_INLIERS.description == "no_inliers"


def test_small_angle_outranks_views_left_out_and_rejected_still_names_them(rng):
    """Issues 17 and 21 together: with both a rule and min_angle, a point
    answered from a subset whose rays meet below min_angle is SMALL_ANGLE
    (the opt-in flag the caller asked for), its rejected still the wrong
    view; the same point, X and angle as with the rule alone."""
    Ps, xs, bad = scene(rng)
    alone = optri.triangulate(Ps, xs, robust=5.0)
    both = optri.triangulate(Ps, xs, robust=5.0, min_angle=180.0)
    assert (alone.status[bad] == Status.VIEWS_LEFT_OUT).all()
    assert (both.status[bad] == Status.SMALL_ANGLE).all()
    assert (both.status[~bad] == Status.SMALL_ANGLE).all()
    np.testing.assert_array_equal(both.rejected, alone.rejected)
    np.testing.assert_array_equal(both.views, alone.views)
    np.testing.assert_array_equal(both.points, alone.points)
    np.testing.assert_array_equal(both.angle_deg, alone.angle_deg)
    assert Status.SMALL_ANGLE == 6
