/*
 * correct2_test.cpp -- lib/src/correct2.c, the two-view optimal correction
 * in f0-normalised coordinates, and the stopping rule it shares with
 * correct3.c (correct.h).  Oracle: OpenCV's Hartley-Sturm
 * cv::correctMatches, fed the same normalised coordinates (lib/doc/math.md:
 * on raw pixels it loses digits).
 */
#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Dense>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "camera.h"
#include "correct.h"
#include "optri/optri.h"
#include "optri_calls.h"
#include "pencil_oracle.h"
#include "random.h"
#include "scenes.h"

#include "check_util.h"

using namespace optri_test;

namespace
{

// Hartley-Sturm on normalised points.  F is optri's, x0^T F x1 = 0;
// OpenCV's convention is points2^T F points1 = 0, so points1 is view 1.
void hartley_sturm(const double F[3][3], const double x[2][2], double out[2][2])
{
    cv::Mat Fc(3, 3, CV_64F), p1(1, 1, CV_64FC2), p2(1, 1, CV_64FC2), n1, n2;
    for (int i = 0; i < 9; ++i)
        Fc.at<double>(i / 3, i % 3) = F[i / 3][i % 3];
    p1.at<cv::Vec2d>(0) = cv::Vec2d(x[1][0], x[1][1]);
    p2.at<cv::Vec2d>(0) = cv::Vec2d(x[0][0], x[0][1]);
    cv::correctMatches(Fc, p1, p2, n1, n2);
    out[0][0] = n2.at<cv::Vec2d>(0)[0], out[0][1] = n2.at<cv::Vec2d>(0)[1];
    out[1][0] = n1.at<cv::Vec2d>(0)[0], out[1][1] = n1.at<cv::Vec2d>(0)[1];
}

double E_of(const double x[2][2], const double xh[2][2])
{
    double E = 0.0;
    for (int k = 0; k < 2; ++k)
        for (int c = 0; c < 2; ++c)
            E += (x[k][c] - xh[k][c]) * (x[k][c] - xh[k][c]);
    return E;
}

struct Pair {
    optri_rig_t rig;
    double x[2][2]; // normalised observations
};

Pair random_pair(Rng &rng, Family f, double sigma_lo, double sigma_hi)
{
    const Config c = random_config(rng, 2, f, sigma_lo, sigma_hi);
    optri_status_t st;
    Pair p{make_rig(c.P, OPTRI_DEFAULT_F0, &st), {}};
    ck_assert_int_eq(st, OPTRI_OK);
    for (int k = 0; k < 2; ++k)
        p.x[k][0] = c.x[k].x() / p.rig.f0, p.x[k][1] = c.x[k].y() / p.rig.f0;
    return p;
}

} // namespace

START_TEST(correction_is_hartley_sturms_optimum)
{
    Rng rng(111);
    const optri_options_t opt = optri_options_default();
    double worst = 0.0;
    for (int t = 0; t < 3000; ++t) {
        const Pair p = random_pair(rng, t % 3 ? Family::generic : Family::short_baseline, 0.1, 10);
        const double(*F)[3] = p.rig.F[optri_pair_index(0, 1)];
        double xh[2][2], hs[2][2];
        int it = 0;
        ck_assert_int_eq(optri_correct2(F, &p.rig.F_basis[0], p.x, &opt, xh, &it), OPTRI_OK);
        ck_assert_msg(it >= 1 && it <= 10, "trial %d: %d iterations", t, it);
        hartley_sturm(F, p.x, hs);
        // The constraint holds on the corrected points...
        const Eigen::Vector3d a(xh[0][0], xh[0][1], 1.0), b(xh[1][0], xh[1][1], 1.0);
        Eigen::Matrix3d Fe;
        for (int i = 0; i < 9; ++i)
            Fe(i / 3, i % 3) = F[i / 3][i % 3];
        ck_assert_msg(std::fabs(a.dot(Fe * b)) < 1e-14, "trial %d: x0^T F x1 = %g", t,
                      a.dot(Fe * b));
        // ...and E is Hartley-Sturm's, or lower.
        const double E = E_of(p.x, xh), E_hs = E_of(p.x, hs);
        ck_assert_msg(not_above(E, E_hs, 1e-9, 1e-22), "trial %d: E %.17g above H-S %.17g", t, E,
                      E_hs);
        worst = std::fmax(worst, (E - E_hs) / E_hs);
    }
    printf("CORRECT2 3000 pairs: worst (E - E_HS) / E_HS = %+.3g\n", worst);
}
END_TEST

START_TEST(noise_free_points_need_no_correction)
{
    Rng rng(112);
    const optri_options_t opt = optri_options_default();
    for (int t = 0; t < 200; ++t) {
        const Config c = random_config(rng, 2, Family::generic, 1, 1);
        optri_status_t st;
        const optri_rig_t rig = make_rig(c.P, OPTRI_DEFAULT_F0, &st);
        const Points2 clean = project_all(c.P, c.X_true);
        double x[2][2], xh[2][2];
        for (int k = 0; k < 2; ++k)
            x[k][0] = clean[k].x() / rig.f0, x[k][1] = clean[k].y() / rig.f0;
        int it;
        ck_assert_int_eq(optri_correct2(rig.F[0], &rig.F_basis[0], x, &opt, xh, &it), OPTRI_OK);
        ck_assert_msg(E_of(x, xh) < 1e-26, "trial %d: E %g", t, E_of(x, xh));
    }
}
END_TEST

START_TEST(the_iteration_cap_is_reported_not_converged)
{
    Rng rng(113);
    optri_options_t opt = optri_options_default();
    opt.max_iterations = 1; // one step cannot also show that E has settled
    for (int t = 0; t < 100; ++t) {
        const Pair p = random_pair(rng, Family::generic, 1.0, 5.0);
        double xh[2][2];
        int it = 0;
        ck_assert_int_eq(optri_correct2(p.rig.F[0], NULL, p.x, &opt, xh, &it), OPTRI_NOT_CONVERGED);
        ck_assert_int_eq(it, 1);
    }
}
END_TEST

START_TEST(both_points_on_their_epipoles_are_their_own_correction)
{
    // On its epipole a point satisfies x0^T F x1 = 0 with any partner: the
    // data are on the constraint, and the optimum is the data (the rays are
    // the baseline; which point of it is X is the caller's question).
    Rng rng(114);
    const Pair p = random_pair(rng, Family::generic, 1.0, 1.0);
    // The epipoles: null vectors of F^T (view 0) and F (view 1).
    Eigen::Matrix3d F;
    for (int i = 0; i < 9; ++i)
        F(i / 3, i % 3) = p.rig.F[0][i / 3][i % 3];
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(F, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::Vector3d e0 = svd.matrixU().col(2), e1 = svd.matrixV().col(2);
    const double x[2][2] = {{e0(0) / e0(2), e0(1) / e0(2)}, {e1(0) / e1(2), e1(1) / e1(2)}};
    const double y[2][2] = {{x[0][0], x[0][1]}, {p.x[1][0], p.x[1][1]}}; // one of them
    const optri_options_t opt = optri_options_default();
    for (const optri_f_basis_t *basis : {&p.rig.F_basis[0], (const optri_f_basis_t *)NULL})
        for (const auto *in : {&x, &y}) {
            double xh[2][2];
            int it = -1;
            ck_assert_int_eq(optri_correct2(p.rig.F[0], basis, *in, &opt, xh, &it), OPTRI_OK);
            ck_assert_int_eq(it, 0);
            for (int k = 0; k < 2; ++k)
                for (int c = 0; c < 2; ++c)
                    ck_assert_msg(std::fabs(xh[k][c] - (*in)[k][c]) <= 1e-15, "moved by %g",
                                  xh[k][c] - (*in)[k][c]);
        }
}
END_TEST

/* The focus of expansion: pure forward motion makes A antisymmetric (equal
 * singular values, both blocks share each pole), and two points at right
 * angles about the epipoles at equal distance lie on a circle of equal
 * optima (More's hard case, E = d^2 for any line through the epipole).
 * Points within the noise of their epipoles (within 1e-2 px) are where
 * Kanatani's linearisation crawled; every such case must reach the optimum
 * in a few Newton steps.  The reference is the pencil of the cameras'
 * epipolar planes (pencil_oracle.h): next to the epipoles F's own rounding
 * (its rank is 2 only to ~1e-17) shifts the optimum by up to 10 %, and
 * Hartley-Sturm on F inherits that. */
START_TEST(next_to_both_epipoles_the_correction_is_exact_and_quick)
{
    Rng rng(115);
    const optri_options_t opt = optri_options_default();
    int worst_it = 0;
    for (int t = 0; t < 500; ++t) {
        const Config c = random_config(rng, 2, Family::forward_motion, 1, 1);
        optri_status_t st;
        const optri_rig_t rig = make_rig(c.P, OPTRI_DEFAULT_F0, &st);
        const optri_f_basis_t &b = rig.F_basis[0];
        ck_assert(b.finite);
        const double d = rng.log_uniform(1e-9, 1e-2) / rig.f0;
        const double a0 = rng.uniform(0.0, 2.0 * M_PI);
        const double a1 = t % 5 == 0 ? a0 + M_PI / 2 : rng.uniform(0.0, 2.0 * M_PI);
        const double x[2][2] = {{b.e0[0] + d * std::cos(a0), b.e0[1] + d * std::sin(a0)},
                                {b.e1[0] + d * std::cos(a1), b.e1[1] + d * std::sin(a1)}};
        double xh[2][2];
        int it = 0;
        ck_assert_int_eq(optri_correct2(rig.F[0], &b, x, &opt, xh, &it), OPTRI_OK);
        worst_it = std::max(worst_it, it);
        const Eigen::Vector2d x0(x[0][0] * rig.f0, x[0][1] * rig.f0);
        const Eigen::Vector2d x1(x[1][0] * rig.f0, x[1][1] * rig.f0);
        const PencilResult ref = pencil_oracle(c.P[0], c.P[1], x0, x1, rig.f0);
        // In pixels: at most d^2 (moving one point onto the other's line),
        // and the pencil's optimum to ~1e-12 px in the corrected points.
        const double E = E_of(x, xh) * rig.f0 * rig.f0, dp = d * rig.f0, u = 3e-12;
        ck_assert_msg(E <= (dp + u) * (dp + u), "trial %d: E %g > d^2 %g", t, E, dp * dp);
        ck_assert_msg(E <= ref.E + 2.0 * std::sqrt(ref.E) * u + u * u + 1e-9 * ref.E,
                      "trial %d: E %.17g above the pencil's %.17g", t, E, ref.E);
    }
    ck_assert_msg(worst_it <= 20, "%d Newton steps", worst_it);
}
END_TEST

// The stopping rule (correct.h), fed sequences of E.
int stop_after(const std::vector<double> &E, double tol)
{
    optri_stop_t s = optri_stop_init();
    for (size_t i = 0; i < E.size(); ++i)
        if (optri_converged(&s, E[i], tol))
            return static_cast<int>(i) + 1;
    return -1;
}

START_TEST(stopping_rule_stops_when_E_settles_and_not_before)
{
    // Never on the first value: there is nothing to compare with.
    ck_assert_int_eq(stop_after({1.0}, 1e-12), -1);
    // Quadratic convergence: stops at the first change <= tol E.
    ck_assert_int_eq(stop_after({2.0, 1.5, 1.4, 1.4 + 1e-13}, 1e-12), 4);
    // A tiny E: the rounding floor (16 eps sqrt(E)) stops it although the
    // relative change is far above tol.
    ck_assert_int_eq(stop_after({1e-20, 1e-20 + 1e-27}, 1e-12), 2);
    // A change already below 1e-8 E that no longer shrinks is rounding noise.
    ck_assert_int_eq(stop_after({1.0, 1.0 + 5e-9, 1.0 + 1e-9, 1.0 + 5e-9}, 0.0), 4);
    // A genuine oscillation never stops.
    ck_assert_int_eq(stop_after({1.0, 1.2, 1.0, 1.2, 1.0, 1.2, 1.0, 1.2}, 1e-12), -1);
    // NaN never stops.
    ck_assert_int_eq(stop_after({1.0, NAN, NAN, NAN}, 1e-12), -1);
}
END_TEST

int main()
{
    Suite *s = suite_create("correct2");
    TCase *tc = make_tcase("correct2");
    tcase_add_test(tc, correction_is_hartley_sturms_optimum);
    tcase_add_test(tc, noise_free_points_need_no_correction);
    tcase_add_test(tc, the_iteration_cap_is_reported_not_converged);
    tcase_add_test(tc, both_points_on_their_epipoles_are_their_own_correction);
    tcase_add_test(tc, next_to_both_epipoles_the_correction_is_exact_and_quick);
    tcase_add_test(tc, stopping_rule_stops_when_E_settles_and_not_before);
    suite_add_tcase(s, tc);
    return run_suite(s);
}
