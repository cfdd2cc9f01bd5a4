/*
 * point_lm_test.cpp -- lib/src/point_lm.c, Newton / Levenberg-Marquardt on
 * the 3-D point for any number of views: a local minimiser, which must
 * reach the minimum of the basin it starts in and say whether it is
 * stationary there (the certificate and the rescue of optimalN.c decide
 * whether that minimum is the global one).
 * Oracle: the independent Levenberg-Marquardt of tests/support/lm_oracle.h,
 * its multi-start global minimum and its local minima.
 */
#include <cmath>
#include <cstdio>
#include <vector>

#include <Eigen/Dense>

#include "camera.h"
#include "certify.h"
#include "lm_oracle.h"
#include "optimality.h"
#include "optri/optri.h"
#include "optri_calls.h"
#include "point_lm.h"
#include "random.h"
#include "scenes.h"

#include "check_util.h"

using namespace optri_test;

namespace
{

struct Run {
    double E_px2;       // at the returned point
    Eigen::Vector4d Xh; // the returned point
    int iters = 0, stationary = -1;
};

// optri_lm_point() on the rig's matrices from Xh, with the defaults' cap
// and tolerance unless given.
Run lm_point(const optri_rig_t &rig, const Points2 &x, const Eigen::Vector4d &start,
             int max_it = 100, double tol = 1e-12)
{
    double xn[OPTRI_MAX_VIEWS][2], X[4] = {start(0), start(1), start(2), start(3)};
    normalised_points(rig, x, xn);
    Run r;
    const double E = optri_lm_point(rig.n_views, (const double(*)[3][4])rig.P, xn, X, max_it,
                                    tol, &r.iters, &r.stationary);
    r.E_px2 = E * rig.f0 * rig.f0;
    r.Xh = Eigen::Vector4d(X[0], X[1], X[2], X[3]);
    return r;
}

// Whether X is a strict local minimum of E: the central-difference Hessian
// of E (pixels^2, inhomogeneous X) is positive definite, its smallest
// eigenvalue above 1e-9 of its largest.  The oracle's LM stops on its
// Gauss-Newton gain, which a saddle of E also satisfies.
bool strict_minimum(const std::vector<Mat34> &P, const Points2 &x, const Eigen::Vector3d &X)
{
    const double h = 1e-4 * (1.0 + X.norm());
    auto E = [&](const Eigen::Vector3d &Y) { return reprojection_error(P, x, Y); };
    Eigen::Matrix3d H;
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) {
            const Eigen::Vector3d a = h * Eigen::Vector3d::Unit(i);
            const Eigen::Vector3d b = h * Eigen::Vector3d::Unit(j);
            H(i, j) = (E(X + a + b) - E(X + a - b) - E(X - a + b) + E(X - a - b)) / (4.0 * h * h);
        }
    const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(H).eigenvalues();
    return ev(0) > 1e-9 * ev(2) && ev(2) > 0.0;
}

optri_rig_t rig_of(const std::vector<Mat34> &P, bool *ok)
{
    optri_status_t st;
    const optri_rig_t rig = make_rig(P, OPTRI_DEFAULT_F0, &st);
    *ok = st == OPTRI_OK;
    return rig;
}

} // namespace

START_TEST(from_the_linear_point_it_reaches_the_global_minimum_of_a_generic_rig)
{
    Rng rng(1611);
    for (int t = 0; t < 300; ++t) {
        const int n = 2 + t % 7;
        const Config c = random_config(rng, n, Family::generic, 0.1, 5.0);
        bool ok;
        const optri_rig_t rig = rig_of(c.P, &ok);
        ck_assert(ok);
        const OracleResult o = lm_oracle(c.P, c.x);
        const Run r = lm_point(rig, c.x, triangulate_dlt(c.P, c.x));
        ck_assert_msg(r.stationary == 1, "config %d, %d views: not stationary", t, n);
        ck_assert_msg(close(r.E_px2, o.E, 1e-9, 1e-18), "config %d: E %.15g px^2, oracle %.15g", t,
                      r.E_px2, o.E);
        // The claimed E is the error of the returned point, unit norm, w >= 0.
        const double E_X = reprojection_error_h(c.P, c.x, r.Xh);
        ck_assert_msg(within_gap(E_X, r.E_px2) && within_gap(r.E_px2, E_X),
                      "config %d: E %.17g, of its point %.17g", t, r.E_px2, E_X);
        ck_assert(close(r.Xh.norm(), 1.0, 1e-14) && r.Xh(3) >= 0.0);
    }
}
END_TEST

START_TEST(a_start_in_the_wrong_basin_reaches_its_own_minimum_and_says_so)
{
    // Forward motion and short baselines with gross noise have several
    // minima.  Started next to a local minimum that is not the global one,
    // the solver must settle there -- the oracle's E of that minimum,
    // stationary -- not claim the global one, and not wander: it is a
    // local method, and saying "stationary" is all it may say (the
    // certificate, on that point, refuses).
    Rng rng(1612);
    const Family families[] = {Family::forward_motion, Family::short_baseline};
    int tested = 0;
    for (int t = 0; t < 600 && tested < 40; ++t) {
        const Family f = families[t % 2];
        const Config c = random_config(rng, 2 + (t / 2) % 4, f, 1.0, 30.0);
        bool ok;
        const optri_rig_t rig = rig_of(c.P, &ok);
        if (!ok)
            continue;
        const OracleResult o = lm_oracle(c.P, c.x);
        for (size_t i = 1; i < o.minima.size(); ++i) {
            const LocalMinimum &m = o.minima[i];
            if (!(m.E > o.E * (1.0 + 1e-4)) || !(m.Xh(3) > 1e-6) ||
                !strict_minimum(c.P, c.x, m.Xh.head<3>() / m.Xh(3)))
                continue;
            // A start in its basin: the minimum moved by 1e-6 of its
            // distance from the origin, which the oracle's own LM brings
            // back to it.
            Eigen::Vector4d start = m.Xh;
            start.head<3>() += 1e-6 * m.Xh.head<3>().norm() * rng.unit_vector();
            Eigen::Vector4d back = start;
            const double E_back = lm_local(c.P, c.x, back);
            if (!close(E_back, m.E, 1e-9))
                continue; // the move left the basin: not this case
            const Run r = lm_point(rig, c.x, start);
            ck_assert_msg(r.stationary == 1, "%s config %d: not stationary at E %.12g px^2",
                          family_name(f), t, r.E_px2);
            ck_assert_msg(close(r.E_px2, m.E, 1e-8, 1e-18),
                          "%s config %d: E %.12g px^2, its basin's minimum %.12g (global %.12g)",
                          family_name(f), t, r.E_px2, m.E, o.E);
            ck_assert(r.E_px2 > o.E);
            double xn[OPTRI_MAX_VIEWS][2];
            normalised_points(rig, c.x, xn);
            const double X[4] = {r.Xh(0), r.Xh(1), r.Xh(2), r.Xh(3)};
            ck_assert(!optri_certify_global_min(rig.n_views, (const double(*)[3][4])rig.P, xn, X));
            ++tested;
        }
    }
    printf("POINT_LM %d starts in a basin not the global one\n", tested);
    ck_assert_msg(tested >= 10, "only %d local minima found to start from", tested);
}
END_TEST

START_TEST(the_iteration_cap_is_not_stationary_and_never_worse_than_the_start)
{
    Rng rng(1613);
    for (int t = 0; t < 100; ++t) {
        const Config c = random_config(rng, 2 + t % 5, Family::generic, 1.0, 5.0);
        bool ok;
        const optri_rig_t rig = rig_of(c.P, &ok);
        ck_assert(ok);
        // Far from the minimum: the point moved by 0.3 (the scene is unit size).
        Eigen::Vector4d start(c.X_true(0), c.X_true(1), c.X_true(2), 1.0);
        start.head<3>() += 0.3 * rng.unit_vector();
        const double E0 = reprojection_error_h(c.P, c.x, start);
        const Run r = lm_point(rig, c.x, start, 1);
        ck_assert_int_eq(r.iters, 1);
        ck_assert_msg(r.stationary == 0, "config %d: stationary after one step", t);
        ck_assert(not_above(r.E_px2, E0, 1e-12));
    }
}
END_TEST

START_TEST(a_start_on_a_principal_plane_has_no_projection)
{
    // Camera 0 is K [I | 0], whose principal plane is z = 0 exactly (its
    // last row stays (0 0 c 0) however the rig scales it); the start is a
    // point of that plane away from the centre.
    Rng rng(1614);
    Config c = random_config(rng, 3, Family::generic);
    Mat34 I0 = Mat34::Zero();
    I0.leftCols<3>() = Eigen::Matrix3d::Identity();
    c.P[0] = intrinsic_matrix(Intrinsics()) * I0;
    bool ok;
    const optri_rig_t rig = rig_of(c.P, &ok);
    ck_assert(ok);
    const Run r = lm_point(rig, c.x, Eigen::Vector4d(1.0, 2.0, 0.0, 1.0));
    ck_assert_msg(std::isinf(r.E_px2) && r.E_px2 > 0.0, "E %g", r.E_px2);
}
END_TEST

int main()
{
    Suite *s = suite_create("point_lm");
    TCase *tc = make_tcase("core");
    tcase_add_test(tc, from_the_linear_point_it_reaches_the_global_minimum_of_a_generic_rig);
    tcase_add_test(tc, a_start_in_the_wrong_basin_reaches_its_own_minimum_and_says_so);
    tcase_add_test(tc, the_iteration_cap_is_not_stationary_and_never_worse_than_the_start);
    tcase_add_test(tc, a_start_on_a_principal_plane_has_no_projection);
    suite_add_tcase(s, tc);
    return run_suite(s);
}
