/*
 * point_status_test.cpp -- lib/src/point_status.c, the one decision of a
 * point's status from its facts.  The oracle is the table of
 * lib/doc/math.md ("A point's status", "Degenerate"): each case sets the
 * facts of one situation and expects the status the table gives it, and
 * the order of the table (degenerate before not converged before the
 * outputs' checks before the depth votes) is pinned by facts that would
 * each give another status alone.
 */
#include <cmath>

#include "point_status.h"
#include "tolerances.h"

#include "check_util.h"

namespace
{

// A point every fact speaks for: two centres, a finite point whose rays
// meet at a right angle, settled, finite, in front of both views.
optri_point_facts_t settled_point()
{
    optri_point_facts_t f = optri_point_facts_init(1, 2);
    f.found = 1;
    f.rays_measured = 1;
    f.rays_cond = 1.0;
    f.err_px2 = 0.5;
    f.X_finite = 1;
    f.depths.front = 2;
    return f;
}

} // namespace

START_TEST(a_settled_point_in_front_of_its_views_is_ok)
{
    const optri_point_facts_t f = settled_point();
    ck_assert_int_eq(optri_point_status(&f), OPTRI_OK);
}
END_TEST

START_TEST(facts_nobody_measured_count_against_the_point)
{
    // Zero is "not known": the facts before anything was found are a
    // degenerate point, not an OK one.
    const optri_point_facts_t f = optri_point_facts_init(1, 2);
    ck_assert(optri_point_views_fix(&f));
    ck_assert(!optri_point_determined(&f));
    ck_assert_int_eq(optri_point_status(&f), OPTRI_DEGENERATE);
}
END_TEST

START_TEST(views_from_one_centre_or_a_rig_that_fixes_nothing_are_degenerate)
{
    optri_point_facts_t f = settled_point();
    f.centres = 1;
    ck_assert(!optri_point_views_fix(&f));
    ck_assert_int_eq(optri_point_status(&f), OPTRI_DEGENERATE);
    f = settled_point();
    f.rig_fixes_points = 0;
    ck_assert(!optri_point_views_fix(&f));
    ck_assert_int_eq(optri_point_status(&f), OPTRI_DEGENERATE);
}
END_TEST

START_TEST(rays_that_meet_below_the_minimum_parallax_are_degenerate)
{
    optri_point_facts_t f = settled_point();
    f.rays_cond = 0.5 * OPTRI_MIN_PARALLAX;
    ck_assert_int_eq(optri_point_status(&f), OPTRI_DEGENERATE);
    f.rays_cond = OPTRI_MIN_PARALLAX; // the bound itself is not above it
    ck_assert_int_eq(optri_point_status(&f), OPTRI_DEGENERATE);
    f.rays_cond = 2.0 * OPTRI_MIN_PARALLAX;
    ck_assert_int_eq(optri_point_status(&f), OPTRI_OK);
    f.rays_cond = NAN; // NaN fails the test
    ck_assert_int_eq(optri_point_status(&f), OPTRI_DEGENERATE);
}
END_TEST

START_TEST(the_linear_method_asks_its_dlt_not_the_rays)
{
    optri_point_facts_t f = settled_point();
    f.rays_measured = 0;
    f.rays_cond = 0.0; // not measured: not read
    ck_assert_int_eq(optri_point_status(&f), OPTRI_OK);
    f.dlt_line = 1;
    ck_assert_int_eq(optri_point_status(&f), OPTRI_DEGENERATE);
}
END_TEST

START_TEST(no_point_found_is_degenerate_even_when_capped)
{
    optri_point_facts_t f = settled_point();
    f.found = 0;
    f.capped = 1;
    f.primary_failed = 1;
    ck_assert_int_eq(optri_point_status(&f), OPTRI_DEGENERATE);
}
END_TEST

START_TEST(an_iteration_at_its_cap_is_not_converged_whatever_its_depths)
{
    optri_point_facts_t f = settled_point();
    f.capped = 1;
    f.depths.behind = 1; // would be behind_camera if it had settled
    f.at_infinity = 1;   // and degenerate at step 3
    ck_assert_int_eq(optri_point_status(&f), OPTRI_NOT_CONVERGED);
}
END_TEST

START_TEST(a_beaten_primary_is_not_converged_unless_a_wider_search_confirmed_it)
{
    optri_point_facts_t f = settled_point();
    f.primary_failed = 1;
    ck_assert_int_eq(optri_point_status(&f), OPTRI_NOT_CONVERGED);
    f.confirmed = 1;
    ck_assert_int_eq(optri_point_status(&f), OPTRI_OK);
    f.capped = 1; // confirmation does not lift a cap
    ck_assert_int_eq(optri_point_status(&f), OPTRI_NOT_CONVERGED);
}
END_TEST

START_TEST(a_point_at_infinity_or_of_infinite_error_is_degenerate)
{
    optri_point_facts_t f = settled_point();
    f.at_infinity = 1;
    ck_assert_int_eq(optri_point_status(&f), OPTRI_DEGENERATE);
    f = settled_point();
    f.X_finite = 0;
    ck_assert_int_eq(optri_point_status(&f), OPTRI_DEGENERATE);
    f = settled_point();
    f.err_px2 = INFINITY;
    ck_assert_int_eq(optri_point_status(&f), OPTRI_DEGENERATE);
    f.err_px2 = NAN;
    ck_assert_int_eq(optri_point_status(&f), OPTRI_DEGENERATE);
}
END_TEST

START_TEST(a_projective_frame_checks_neither_infinity_nor_depths)
{
    optri_point_facts_t f = settled_point();
    f.projective = 1;
    f.at_infinity = 1;
    f.X_finite = 0;
    f.depths.behind = 1;
    ck_assert_int_eq(optri_point_status(&f), OPTRI_OK);
    f.err_px2 = NAN; // but its error must be finite
    ck_assert_int_eq(optri_point_status(&f), OPTRI_DEGENERATE);
}
END_TEST

START_TEST(depth_votes_decide_a_settled_point)
{
    optri_point_facts_t f = settled_point();
    f.depths.front = 0, f.depths.behind = 3; // a mirrored frame
    ck_assert_int_eq(optri_point_status(&f), OPTRI_OK);
    f.depths.front = 1, f.depths.behind = 2; // in front of some, behind others
    ck_assert_int_eq(optri_point_status(&f), OPTRI_BEHIND_CAMERA);
    f.depths.flat = 1; // on a principal plane: at infinity in that image
    ck_assert_int_eq(optri_point_status(&f), OPTRI_DEGENERATE);
    f.depths.front = f.depths.behind = f.depths.flat = 0; // affine views: no vote
    ck_assert_int_eq(optri_point_status(&f), OPTRI_OK);
}
END_TEST

START_TEST(cheirality_reads_the_votes_of_one_point)
{
    // Camera 0 at the origin looking down +z, camera 1 at x = 1 looking
    // down -z (P = [R | -R C] with R = diag(1, -1, -1)).
    const double P[2][3][4] = {{{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}},
                               {{1, 0, 0, -1}, {0, -1, 0, 0}, {0, 0, -1, 0}}};
    const double sign[2] = {1.0, 1.0};
    const double between[4] = {0.5, 0.0, 2.0, 1.0}; // in front of 0, behind 1
    ck_assert_int_eq(optri_cheirality(2, P, sign, between), OPTRI_BEHIND_CAMERA);
    ck_assert_int_eq(optri_cheirality(1, P, sign, between), OPTRI_OK);
    const double on_plane[4] = {0.5, 0.0, 0.0, 1.0}; // on both principal planes
    ck_assert_int_eq(optri_cheirality(2, P, sign, on_plane), OPTRI_DEGENERATE);
}
END_TEST

START_TEST(the_error_comparisons_allow_the_rounding_floor_and_fail_on_nan)
{
    ck_assert(optri_e_consistent(1.0, 1.0 + 0.5 * OPTRI_E_CONSISTENCY));
    ck_assert(!optri_e_consistent(1.0, 1.0 + 2.0 * OPTRI_E_CONSISTENCY));
    ck_assert(optri_e_consistent(0.0, 0.5 * OPTRI_E_ROUNDING_FLOOR));
    ck_assert(!optri_e_consistent(1.0, NAN));
    ck_assert(!optri_e_beaten(1.0 + 0.5 * OPTRI_E_BEATEN, 1.0));
    ck_assert(optri_e_beaten(1.0 + 2.0 * OPTRI_E_BEATEN, 1.0));
    ck_assert(!optri_e_beaten(0.5 * OPTRI_E_ROUNDING_FLOOR, 0.0));
    ck_assert(optri_e_beaten(INFINITY, 1.0)); // no point is beaten by any
    ck_assert(optri_e_beaten(NAN, 1.0));
}
END_TEST

int main()
{
    Suite *s = suite_create("point_status");
    TCase *tc = optri_test::make_tcase("core");
    tcase_add_test(tc, a_settled_point_in_front_of_its_views_is_ok);
    tcase_add_test(tc, facts_nobody_measured_count_against_the_point);
    tcase_add_test(tc, views_from_one_centre_or_a_rig_that_fixes_nothing_are_degenerate);
    tcase_add_test(tc, rays_that_meet_below_the_minimum_parallax_are_degenerate);
    tcase_add_test(tc, the_linear_method_asks_its_dlt_not_the_rays);
    tcase_add_test(tc, no_point_found_is_degenerate_even_when_capped);
    tcase_add_test(tc, an_iteration_at_its_cap_is_not_converged_whatever_its_depths);
    tcase_add_test(tc, a_beaten_primary_is_not_converged_unless_a_wider_search_confirmed_it);
    tcase_add_test(tc, a_point_at_infinity_or_of_infinite_error_is_degenerate);
    tcase_add_test(tc, a_projective_frame_checks_neither_infinity_nor_depths);
    tcase_add_test(tc, depth_votes_decide_a_settled_point);
    tcase_add_test(tc, cheirality_reads_the_votes_of_one_point);
    tcase_add_test(tc, the_error_comparisons_allow_the_rounding_floor_and_fail_on_nan);
    suite_add_tcase(s, tc);
    return optri_test::run_suite(s);
}
