/*
 * certify_test.cpp -- lib/src/certify.c, the proof that a stationary point
 * of the reprojection error is its global minimum.  A certificate that
 * wrongly said "global" would let the N-view solver skip its rescue, so
 * the cases pin both halves: what it proves, and what it must refuse.
 * Oracle: the independent multi-start Levenberg-Marquardt minimiser
 * (tests/support/lm_oracle.h), whose every local minimum is at hand; the
 * candidates handed to the certificate are the oracle's points, never
 * optri's.
 */
#include <cmath>
#include <cstdio>
#include <vector>

#include <Eigen/Dense>

#include "camera.h"
#include "certify.h"
#include "lm_oracle.h"
#include "optri/optri.h"
#include "optri_calls.h"
#include "random.h"
#include "scenes.h"

#include "check_util.h"

using namespace optri_test;

namespace
{

// The certificate on the rig's matrices and the observations x (pixels).
int certify(const optri_rig_t &rig, const Points2 &x, const Eigen::Vector4d &Xh)
{
    double xn[OPTRI_MAX_VIEWS][2];
    normalised_points(rig, x, xn);
    const double X[4] = {Xh(0), Xh(1), Xh(2), Xh(3)};
    return optri_certify_global_min(rig.n_views, (const double(*)[3][4])rig.P, xn, X);
}

optri_rig_t rig_of(const std::vector<Mat34> &P)
{
    optri_status_t st;
    const optri_rig_t rig = make_rig(P, OPTRI_DEFAULT_F0, &st);
    ck_assert_int_eq(st, OPTRI_OK);
    return rig;
}

} // namespace

START_TEST(noise_free_data_are_certified)
{
    // E = 0 at the true point: every cone is its ray, the region of better
    // points is the point itself, and E is convex there.
    Rng rng(1601);
    for (int t = 0; t < 200; ++t) {
        const int n = 2 + t % 7;
        const Config c = random_config(rng, n, Family::generic);
        const optri_rig_t rig = rig_of(c.P);
        const Points2 clean = project_all(c.P, c.X_true);
        const Eigen::Vector4d Xh = Eigen::Vector4d(c.X_true(0), c.X_true(1), c.X_true(2), 1.0);
        ck_assert_msg(certify(rig, clean, Xh.normalized()) == 1, "config %d, %d views", t, n);
    }
}
END_TEST

START_TEST(the_global_minimum_of_moderate_noise_is_certified_and_nothing_beats_it)
{
    // Generic rigs, 0.1 .. 2 px: the error is convex about its minimum, so
    // the proof should go through nearly always; and whatever it proves,
    // no start of the oracle beats.
    Rng rng(1602);
    int certified = 0, total = 0;
    for (int t = 0; t < 300; ++t) {
        const int n = 2 + t % 5;
        const Config c = random_config(rng, n, Family::generic, 0.1, 2.0);
        const optri_rig_t rig = rig_of(c.P);
        const OracleResult o = lm_oracle(c.P, c.x);
        ++total;
        if (certify(rig, c.x, o.Xh) == 1) {
            ++certified;
            for (const LocalMinimum &m : o.minima)
                ck_assert_msg(not_above(o.E, m.E, 1e-9, 1e-18), "config %d: certified %.12g, %.12g",
                              t, o.E, m.E);
        }
    }
    printf("CERTIFY moderate noise: %d of %d global minima certified\n", certified, total);
    ck_assert_msg(certified >= 0.95 * total, "only %d of %d certified", certified, total);
}
END_TEST

START_TEST(a_stationary_point_that_is_not_the_global_one_is_refused)
{
    // Forward motion and short baselines with gross noise: the error has
    // several minima (lib/doc/math.md, "Safeguards").  Each local minimum
    // the oracle found above its best is a stationary point that a better
    // one beats: the certificate must never prove it.
    Rng rng(1603);
    const Family families[] = {Family::forward_motion, Family::short_baseline,
                               Family::near_epipole};
    int refused = 0, configs = 0;
    for (int t = 0; t < 600 && refused < 60; ++t) {
        const Family f = families[t % 3];
        const int n = 2 + (t / 3) % 4;
        const Config c = random_config(rng, n, f, 1.0, 30.0);
        optri_status_t st;
        const optri_rig_t rig = make_rig(c.P, OPTRI_DEFAULT_F0, &st);
        if (st != OPTRI_OK)
            continue;
        const OracleResult o = lm_oracle(c.P, c.x);
        if (o.minima.size() < 2)
            continue;
        ++configs;
        for (size_t i = 1; i < o.minima.size(); ++i) {
            const LocalMinimum &m = o.minima[i];
            if (!(m.E > o.E * (1.0 + 1e-6) + 1e-12) || !(std::fabs(m.Xh(3)) > 1e-9))
                continue;
            ck_assert_msg(certify(rig, c.x, m.Xh) == 0,
                          "%s config %d: a local minimum of E %.12g px^2 certified, the oracle "
                          "has %.12g",
                          family_name(f), t, m.E, o.E);
            ++refused;
        }
    }
    printf("CERTIFY %d local minima, not global, refused (%d configs with several)\n", refused,
           configs);
    ck_assert_msg(refused >= 20, "only %d local minima found to test", refused);
}
END_TEST

START_TEST(a_point_next_to_a_principal_plane_is_refused)
{
    // Two views, view 1 observed 1e-12 .. 1e-3 px from its epipole: the
    // optimum is a point next to camera 0's centre (tests/support/scenes.h,
    // near_epipole), where camera 0's principal plane passes through the
    // region of points as good as it and its error is not smooth (at the
    // centre every ray of camera 0 meets).  No convexity argument holds
    // there: refused, and the caller looks further.
    Rng rng(1604);
    int tested = 0;
    for (int t = 0; t < 400 && tested < 40; ++t) {
        const Config c = random_config(rng, 2, Family::near_epipole);
        const Eigen::Vector3d C0 = camera_centre(c.P[0]);
        if (!((c.X_true - C0).norm() <= 1e-9 * (1.0 + C0.norm())))
            continue; // the other kind of near_epipole configuration
        const optri_rig_t rig = rig_of(c.P);
        const OracleResult o = lm_oracle(c.P, c.x);
        // The oracle's optimum is indeed next to camera 0's principal plane:
        // its depth there is a small part of its distance to camera 1.
        const Eigen::Vector3d X = o.Xh.head<3>() / o.Xh(3);
        const double d0 = std::fabs(depth(c.P[0], X)) / c.P[0].row(2).head<3>().norm();
        const double d1 = (X - camera_centre(c.P[1])).norm();
        ck_assert_msg(d0 < 1e-2 * d1, "config %d: depth %g in camera 0, %g from camera 1", t, d0,
                      d1);
        ck_assert_msg(certify(rig, c.x, o.Xh) == 0, "config %d: certified beside camera 0", t);
        ++tested;
    }
    ck_assert_msg(tested >= 20, "only %d configurations next to camera 0", tested);
}
END_TEST

START_TEST(a_candidate_at_infinity_is_refused)
{
    // No finite chart to prove anything in, whatever the data.
    Rng rng(1605);
    const Config c = random_config(rng, 3, Family::generic);
    const optri_rig_t rig = rig_of(c.P);
    ck_assert_int_eq(certify(rig, c.x, Eigen::Vector4d(0.0, 0.0, 1.0, 0.0)), 0);
}
END_TEST

int main()
{
    Suite *s = suite_create("certify");
    TCase *tc = make_tcase("core");
    tcase_add_test(tc, noise_free_data_are_certified);
    tcase_add_test(tc, the_global_minimum_of_moderate_noise_is_certified_and_nothing_beats_it);
    tcase_add_test(tc, a_stationary_point_that_is_not_the_global_one_is_refused);
    tcase_add_test(tc, a_point_next_to_a_principal_plane_is_refused);
    tcase_add_test(tc, a_candidate_at_infinity_is_refused);
    suite_add_tcase(s, tc);
    return run_suite(s);
}
