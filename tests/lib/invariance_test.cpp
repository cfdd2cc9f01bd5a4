/*
 * invariance_test.cpp -- what must not change the answer: the scale
 * constant f0 (it only conditions the arithmetic, lib/doc/math.md,
 * "Coordinates and scale") and, for three views, the choice of solver: the
 * paper's 9 x 9 path, the 6 x 6 normal-equation path and the four-equation
 * fast path (optri.h, OPTRI_SOLVER_*).  Two-view correction has no solver to
 * choose, so there is nothing of that kind to compare for two views.
 *
 * Tolerances.  E to 1e-9 relative (with the rounding floor of the
 * global-minimum test, 2 sqrt(E) 1e-12 px).  The iteration stops when E
 * changes by <= tol E (tol = 1e-12 by default), and E is stationary at the
 * optimum: moving the corrected points by d along the variety changes E by
 * about |d|^2.  So the stopping rule fixes the points only to about
 * sqrt(tol E); two runs are held to 2 sqrt(tol E) + 1e-9 px, which is still
 * orders of magnitude below any different stopping point (a missed optimum
 * moves points by ~sigma).  X is checked through its projections against
 * the other run's corrected points, with the same tolerance, and in space
 * to what that tolerance allows: 10 (tolerance / f) (d + d^2 / b) for a
 * point at distance d from cameras with baseline b and focal length
 * f >= 300 px (the depth of a short-baseline point is d / b times less
 * certain than its direction).
 */
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <Eigen/Dense>

#include "camera.h"
#include "optri/optri.h"
#include "optri_calls.h"
#include "random.h"
#include "scenes.h"

// Last: check.h defines macros that clash with the C++ library.
#include "check_util.h"

using namespace optri_test;

namespace
{

const double kRelE = 1e-9;
const double kMinFocal = 300.0; // the smallest focal length scenes.h draws

double pixel_tolerance(double E)
{
    return 2.0 * std::sqrt(optri_options_default().tol * E) + 1e-9;
}

struct Worst {
    double E = 0.0, pix = 0.0, X = 0.0;
    int status_mismatch = 0;
    char first_mismatch[200] = "";

    // Both runs must be OPTRI_OK: counts and remembers the first that is not.
    void statuses(const optri_result_t &a, const optri_result_t &b, const char *what, int index)
    {
        if (a.status == OPTRI_OK && b.status == OPTRI_OK)
            return;
        if (status_mismatch++ == 0)
            snprintf(first_mismatch, sizeof first_mismatch,
                     "%s, config %d: status %s / %s (iterations %d / %d, E %.15g / %.15g)", what,
                     index, optri_status_str(a.status), optri_status_str(b.status), a.iterations,
                     b.iterations, a.err_px2, b.err_px2);
    }
};

void check_statuses(const Worst &w, int runs)
{
    ck_assert_msg(w.status_mismatch == 0, "%d of %d runs not both ok; first: %s", w.status_mismatch,
                  runs, w.first_mismatch);
}

// Scale for X: its distance d from the nearest camera centre, times the
// depth amplification 1 + d / b of the baseline b.
double x_scale(const Config &c)
{
    double d = 1e300, b = 0.0;
    for (const Mat34 &P : c.P) {
        d = std::min(d, (camera_centre(P) - c.X_true).norm());
        for (const Mat34 &Q : c.P)
            b = std::max(b, (camera_centre(P) - camera_centre(Q)).norm());
    }
    return d * (1.0 + d / b);
}

// Asserts that b is the same answer as a; updates the worst differences.
void check_same(const Config &c, const optri_result_t &a, const optri_result_t &b, const char *what,
                int index, Worst &w)
{
    // The values are compared whatever the status (a not_converged result
    // still holds the best point found); statuses are checked by the caller
    // after the loop, so that a failure says which of the two differs.
    double dE = std::fabs(a.err_px2 - b.err_px2) / a.err_px2;
    w.E = std::max(w.E, dE);
    ck_assert_msg(close(a.err_px2, b.err_px2, kRelE, 2.0 * std::sqrt(a.err_px2) * 1e-12),
                  "%s, config %d: err_px2 %.15g vs %.15g", what, index, a.err_px2, b.err_px2);
    double tol = pixel_tolerance(a.err_px2);
    for (size_t k = 0; k < c.P.size(); ++k) {
        int v = static_cast<int>(k);
        double d = (corrected_point(a, v) - corrected_point(b, v)).norm();
        double dp = (corrected_point(a, v) - project(c.P[k], result_point(b))).norm();
        w.pix = std::max(w.pix, std::max(d, dp) / tol);
        ck_assert_msg(d <= tol, "%s, config %d: corrected point %d differs by %.3g px (E %.6g)",
                      what, index, v, d, a.err_px2);
        ck_assert_msg(dp <= tol,
                      "%s, config %d: X of one run projects %.3g px from the other's "
                      "corrected point %d",
                      what, index, dp, v);
    }
    double dX = (result_point(a) - result_point(b)).norm() / x_scale(c);
    double tolX = 10.0 * tol / kMinFocal;
    w.X = std::max(w.X, dX / tolX);
    ck_assert_msg(dX <= tolX, "%s, config %d: X differs by %.3g of its scale (allowed %.3g)", what,
                  index, dX, tolX);
}

void f0_invariance(int n_views, optri_method_t method, std::uint64_t seed)
{
    const Family families[] = {Family::generic, Family::skewed, Family::collinear};
    // The ends of the documented range (issue 11, point 5) with the values
    // of ordinary use.
    const std::vector<double> f0s = {1.0, 1e4, 37.5, OPTRI_F0_MIN, OPTRI_F0_MAX};
    Rng rng(seed);
    Worst w;
    const optri_options_t opt = options(method);
    for (int i = 0; i < 300; ++i) {
        Config c = random_config(rng, n_views, families[i % 3]);
        optri_status_t st;
        optri_rig_t ref_rig = make_rig(c.P, OPTRI_DEFAULT_F0, &st);
        ck_assert_int_eq(st, OPTRI_OK);
        optri_result_t ref = triangulate(ref_rig, opt, c.x);
        for (double f0 : f0s) {
            optri_rig_t rig = make_rig(c.P, f0, &st);
            ck_assert_msg(st == OPTRI_OK, "f0 = %g: rig status %s", f0, optri_status_str(st));
            char what[64];
            snprintf(what, sizeof what, "%d views, f0 = %g vs 600", n_views, f0);
            optri_result_t r = triangulate(rig, opt, c.x);
            check_same(c, ref, r, what, i, w);
            w.statuses(ref, r, what, i);
        }
    }
    printf("INVARIANCE %s %d views, f0 in {%g, 1, 37.5, 600, 1e4, %g}: worst relative dE %.3g, "
           "points %.3g of the tolerance, X %.3g of its tolerance\n",
           method == OPTRI_METHOD_OPTIMAL ? "optimal" : "linear", n_views, OPTRI_F0_MIN,
           OPTRI_F0_MAX, w.E, w.pix, w.X);
    check_statuses(w, 300 * (int)f0s.size());
}

// Every solver against the paper's path, on the same configurations.
void solver_equivalence(int n_views, std::uint64_t seed)
{
    const Family families[] = {Family::generic, Family::skewed, Family::collinear,
                               Family::short_baseline, Family::trifocal_plane};
    Rng rng(seed);
    Worst w[kSolverCount];
    int iter_diff[kSolverCount] = {0};
    for (int i = 0; i < 1000; ++i) {
        Config c = random_config(rng, n_views, families[i % 5]);
        optri_status_t st;
        optri_rig_t rig = make_rig(c.P, OPTRI_DEFAULT_F0, &st);
        ck_assert_int_eq(st, OPTRI_OK);
        optri_result_t a = triangulate(rig, options(OPTRI_METHOD_OPTIMAL, OPTRI_SOLVER_PAPER), c.x);
        for (int s = 1; s < kSolverCount; ++s) {
            optri_result_t b = triangulate(rig, options(OPTRI_METHOD_OPTIMAL, kSolvers[s]), c.x);
            iter_diff[s] = std::max(iter_diff[s], std::abs(a.iterations - b.iterations));
            char what[64];
            snprintf(what, sizeof what, "%d views, paper vs %s solver", n_views,
                     solver_name(kSolvers[s]));
            check_same(c, a, b, what, i, w[s]);
            w[s].statuses(a, b, what, i);
        }
    }
    for (int s = 1; s < kSolverCount; ++s) {
        printf(
            "INVARIANCE %d views, PAPER vs %s solver over 1000 configs: worst relative dE "
            "%.3g, points %.3g of the tolerance, X %.3g of its tolerance, iteration counts differ "
            "by <= %d\n",
            n_views, solver_name(kSolvers[s]), w[s].E, w[s].pix, w[s].X, iter_diff[s]);
        check_statuses(w[s], 1000);
    }
}

} // namespace

START_TEST(two_view_optimal_results_do_not_depend_on_f0)
{
    f0_invariance(2, OPTRI_METHOD_OPTIMAL, 4001);
}
END_TEST

START_TEST(three_view_optimal_results_do_not_depend_on_f0)
{
    f0_invariance(3, OPTRI_METHOD_OPTIMAL, 4002);
}
END_TEST

START_TEST(linear_results_do_not_depend_on_f0)
{
    f0_invariance(2, OPTRI_METHOD_LINEAR, 4003);
    f0_invariance(3, OPTRI_METHOD_LINEAR, 4004);
}
END_TEST

START_TEST(three_view_paper_normal_and_fast_solvers_reach_the_same_optimum)
{
    solver_equivalence(3, 4005);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("invariance");
    TCase *tc = make_tcase("invariance");
    tcase_add_test(tc, two_view_optimal_results_do_not_depend_on_f0);
    tcase_add_test(tc, three_view_optimal_results_do_not_depend_on_f0);
    tcase_add_test(tc, linear_results_do_not_depend_on_f0);
    tcase_add_test(tc, three_view_paper_normal_and_fast_solvers_reach_the_same_optimum);
    suite_add_tcase(s, tc);
    return run_suite(s);
}
