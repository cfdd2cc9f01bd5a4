/*
 * covariance_test.cpp -- the statistics of the n-view optimum and the
 * honesty of its covariance.
 *
 *  - To first order f0^2 E / sigma^2 = err_px2 / sigma^2 is chi-squared with
 *    d = 2n - 3 degrees of freedom (lib/doc/math.md): mean d, standard
 *    deviation sqrt(2 d).
 *  - With the true sigma, (X - X_true)^T V^-1 (X - X_true) is chi-squared
 *    with 3 degrees of freedom: mean 3, variance 6.
 *  - With each point's own estimate sigma^2 = E / d it is 3 F(3, d), mean
 *    3 d / (d - 2), variance 6 d^2 (d + 1) / ((d - 2)^2 (d - 4)) (finite for
 *    d > 4, that is n >= 4).
 * Each mean is accepted within 5 standard errors of its samples' count; the
 * second-order bias at sigma = 1 px (O(sigma^2 / f^2)) is far below that.
 * The covariance itself is checked against sigma^2 (sum A_k^T A_k)^-1
 * built here with Eigen.
 */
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

const double kSigma = 1.0;

// sigma^2 (sum_k A_k^T A_k)^-1 with A_k the pixel Jacobian of view k at X.
Eigen::Matrix3d kcr(const std::vector<Mat34> &P, const Eigen::Vector3d &X, double sigma)
{
    Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
    for (const Mat34 &Pk : P) {
        const Eigen::Vector3d p = Pk * X.homogeneous();
        Eigen::Matrix<double, 2, 3> A;
        for (int c = 0; c < 3; ++c) {
            A(0, c) = (Pk(0, c) * p(2) - p(0) * Pk(2, c)) / (p(2) * p(2));
            A(1, c) = (Pk(1, c) * p(2) - p(1) * Pk(2, c)) / (p(2) * p(2));
        }
        H += A.transpose() * A;
    }
    return sigma * sigma * H.inverse();
}

struct Run {
    std::vector<double> chi2_E, q_true, q_est;
    int views = 0;
};

/* n points through one random generic rig of N views, sigma = 1 px, through
 * the lean batch with the covariance asked for (sigma given, then
 * estimated). */
Run run(int N, int n, std::uint64_t seed)
{
    Rng rng(seed);
    Config c = random_config(rng, N, Family::generic);
    optri_status_t st;
    const optri_rig_t rig = make_rig(c.P, OPTRI_DEFAULT_F0, &st);
    ck_assert_int_eq(st, OPTRI_OK);
    std::vector<double> x(n * N * 2);
    std::vector<Eigen::Vector3d> Xt(n);
    for (int i = 0; i < n; ++i) {
        Xt[i] = rng.in_cube(1.0);
        const Points2 p = noisy_projections(rng, c.P, Xt[i], kSigma);
        for (int k = 0; k < N; ++k)
            x[(i * N + k) * 2] = p[k](0), x[(i * N + k) * 2 + 1] = p[k](1);
    }
    Run r;
    r.views = N;
    for (int estimate = 0; estimate < 2; ++estimate) {
        std::vector<double> X(n * 3), E(n), V(n * 9), s(n);
        std::vector<optri_status_t> S(n);
        optri_points_out_t out = {};
        out.X_world = reinterpret_cast<double(*)[3]>(X.data());
        out.err_px2 = E.data();
        out.status = S.data();
        out.covariance = reinterpret_cast<double(*)[3][3]>(V.data());
        out.sigma_px = s.data();
        optri_options_t opt = optri_options_default();
        opt.sigma_px = estimate ? 0.0 : kSigma;
        ck_assert_int_eq(
            optri_rig_triangulate_points(
                &rig, &opt, n, reinterpret_cast<const double(*)[2]>(x.data()), nullptr, &out),
            OPTRI_OK);
        for (int i = 0; i < n; ++i) {
            ck_assert_msg(S[i] == OPTRI_OK, "%d views, point %d: %s", N, i, optri_status_str(S[i]));
            const Eigen::Vector3d Xi(X[i * 3], X[i * 3 + 1], X[i * 3 + 2]);
            const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> Vi(&V[i * 9]);
            const double d = 2.0 * N - 3.0;
            const double sig = estimate ? std::sqrt(E[i] / d) : kSigma;
            ck_assert_msg(close(s[i], sig, 1e-12), "%d views, point %d: sigma %.17g, want %.17g", N,
                          i, s[i], sig);
            // The covariance is the one built here, to rounding.
            const Eigen::Matrix3d ref = kcr(c.P, Xi, sig);
            ck_assert_msg((Vi - ref).norm() <= 1e-9 * ref.norm(),
                          "%d views, point %d: covariance off by %.3g relative", N, i,
                          (Vi - ref).norm() / ref.norm());
            const Eigen::Vector3d e = Xi - Xt[i];
            const double q = e.dot(Vi.inverse() * e);
            (estimate ? r.q_est : r.q_true).push_back(q);
            if (!estimate)
                r.chi2_E.push_back(E[i] / (kSigma * kSigma));
        }
    }
    return r;
}

double mean(const std::vector<double> &v)
{
    double s = 0.0;
    for (double x : v)
        s += x;
    return s / static_cast<double>(v.size());
}

const int kViewCounts[] = {4, 5, 6, 8, 10, 12, 16};

} // namespace

START_TEST(n_view_error_is_chi_squared_with_2n_minus_3_degrees_of_freedom)
{
    for (int N : kViewCounts) {
        if (N > OPTRI_MAX_VIEWS)
            continue;
        const int n = 4000;
        const Run r = run(N, n, 700 + N);
        const double d = 2.0 * N - 3.0, m = mean(r.chi2_E), se = std::sqrt(2.0 * d / n);
        printf("STATISTICS %2d views, %d points, sigma %.1f px: mean err_px2 / sigma^2 = %.4f "
               "(expect %g, standard error %.3f)\n",
               N, n, kSigma, m, d, se);
        ck_assert_msg(std::fabs(m - d) <= 5.0 * se, "%d views: mean %.4f, expected %g +- %.3f", N,
                      m, d, 5.0 * se);
    }
}
END_TEST

START_TEST(covariance_is_honest_with_the_true_and_the_estimated_sigma)
{
    for (int N : kViewCounts) {
        if (N > OPTRI_MAX_VIEWS)
            continue;
        const int n = 20000;
        const Run r = run(N, n, 800 + N);
        const double d = 2.0 * N - 3.0;
        const double m_true = mean(r.q_true), se_true = std::sqrt(6.0 / n);
        const double want_est = 3.0 * d / (d - 2.0);
        const double se_est =
            std::sqrt(6.0 * d * d * (d + 1.0) / ((d - 2.0) * (d - 2.0) * (d - 4.0)) / n);
        const double m_est = mean(r.q_est);
        printf("COVARIANCE %2d views, %d points: mean (X - X_true)^T V^-1 (X - X_true) = %.4f "
               "with the true sigma (expect 3, s.e. %.3f), %.4f with the estimated one (expect "
               "3d/(d-2) = %.4f, s.e. %.3f)\n",
               N, n, m_true, se_true, m_est, want_est, se_est);
        ck_assert_msg(std::fabs(m_true - 3.0) <= 5.0 * se_true,
                      "%d views, true sigma: mean %.4f, expected 3 +- %.3f", N, m_true,
                      5.0 * se_true);
        ck_assert_msg(std::fabs(m_est - want_est) <= 5.0 * se_est,
                      "%d views, estimated sigma: mean %.4f, expected %.4f +- %.3f", N, m_est,
                      want_est, 5.0 * se_est);
    }
}
END_TEST

/* The single-point form: optri_rig_covariance() on a result, and its
 * refusals. */
START_TEST(rig_covariance_of_a_result_matches_the_batch_and_refuses_bad_input)
{
    const int N = OPTRI_MAX_VIEWS < 5 ? OPTRI_MAX_VIEWS : 5;
    Rng rng(99);
    Config c = random_config(rng, N, Family::generic);
    optri_status_t st;
    const optri_rig_t rig = make_rig(c.P, OPTRI_DEFAULT_F0, &st);
    Points2 x = c.x;
    x[1] = Eigen::Vector2d(NAN, NAN); // a partial track: the covariance uses its views
    const optri_result_t r = triangulate(rig, optri_options_default(), x);
    ck_assert_int_eq(r.status, OPTRI_OK);
    double V[3][3], sigma;
    ck_assert_int_eq(optri_rig_covariance(&rig, &r, 0.0, V, &sigma), OPTRI_OK);
    std::vector<Mat34> Po;
    for (int k = 0; k < N; ++k)
        if (k != 1)
            Po.push_back(c.P[k]);
    const double d = 2.0 * (N - 1) - 3.0;
    ck_assert_msg(close(sigma, std::sqrt(r.err_px2 / d), 1e-12), "sigma %.17g", sigma);
    const Eigen::Matrix3d ref = kcr(Po, result_point(r), sigma);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            ck_assert_msg(close(V[i][j], ref(i, j), 1e-9, 1e-12 * ref.norm()),
                          "V[%d][%d] %.17g, want %.17g", i, j, V[i][j], ref(i, j));
    ck_assert_int_eq(optri_rig_covariance(&rig, &r, 2.0, V, &sigma), OPTRI_OK);
    ck_assert(sigma == 2.0);
    ck_assert_int_eq(optri_rig_covariance(&rig, &r, -1.0, V, &sigma), OPTRI_ERR_OPTION);
    ck_assert_msg(std::isnan(V[0][0]) && std::isnan(sigma), "refused but written");
    ck_assert_int_eq(optri_rig_covariance(&rig, &r, NAN, V, nullptr), OPTRI_ERR_OPTION);
    ck_assert_int_eq(optri_rig_covariance(nullptr, &r, 0.0, V, nullptr), OPTRI_ERR_NULL);
    optri_result_t bad = r;
    bad.views = 1u << 2; // one view
    ck_assert_int_eq(optri_rig_covariance(&rig, &bad, 0.0, V, nullptr), OPTRI_ERR_SIZE);
    bad.views = r.views | (1u << N); // a view the rig lacks
    ck_assert_int_eq(optri_rig_covariance(&rig, &bad, 0.0, V, nullptr), OPTRI_ERR_SIZE);
    bad = r;
    bad.X_world[0] = NAN;
    ck_assert_int_eq(optri_rig_covariance(&rig, &bad, 0.0, V, nullptr), OPTRI_DEGENERATE);
    ck_assert(std::isnan(V[1][1]));
}
END_TEST

/* Issue 21, point 1: a track seen only in two views that share one centre
 * (in a four-view rig whose other views would fix it) is degenerate, its X
 * that centre.  Its Jacobian there is well conditioned, so the formula
 * gave a covariance of trace ~1e-15: a near-exact point.  The status is
 * the verdict, and the covariance follows it: NaN, and a non-OK return, in
 * the single-point form and in the lean batch, sigma given or estimated. */
START_TEST(track_in_two_views_of_one_centre_has_nan_covariance_and_degenerate_return)
{
    if (OPTRI_MAX_VIEWS < 4)
        return;
    const Intrinsics in;
    const Eigen::Vector3d up(0, 1, 0), C0(0, 0, -5);
    std::vector<Mat34> P = {
        look_at_camera(in, C0, Eigen::Vector3d(0, 0, 0), up),
        look_at_camera(in, C0, Eigen::Vector3d(0.3, 0.1, 0), up), // same centre, turned
        look_at_camera(in, Eigen::Vector3d(4, 0, -3), Eigen::Vector3d(0, 0, 0), up),
        look_at_camera(in, Eigen::Vector3d(-4, 1, -3), Eigen::Vector3d(0, 0, 0), up)};
    optri_status_t st;
    const optri_rig_t rig = make_rig(P, OPTRI_DEFAULT_F0, &st);
    // optri_rig_init() says two centres coincide; the rig serves four views.
    ck_assert_int_eq(st, OPTRI_DEGENERATE);
    ck_assert_int_eq(optri_rig_supports(&rig, OPTRI_METHOD_OPTIMAL), OPTRI_OK);
    Rng rng(2101);
    const Eigen::Vector3d Xt(0.2, -0.1, 0.4);
    Points2 x = noisy_projections(rng, P, Xt, 0.5);
    x[2] = x[3] = Eigen::Vector2d(NAN, NAN);
    const optri_result_t r = triangulate(rig, optri_options_default(), x);
    ck_assert_msg(r.status == OPTRI_DEGENERATE, "status %s", optri_status_str(r.status));
    for (double sigma : {0.5, 0.0}) {
        double V[3][3], s = 1.0;
        ck_assert_int_eq(optri_rig_covariance(&rig, &r, sigma, V, &s), OPTRI_DEGENERATE);
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                ck_assert_msg(std::isnan(V[i][j]), "sigma %g: V[%d][%d] = %g", sigma, i, j,
                              V[i][j]);
        ck_assert(std::isnan(s));

        double X[3], E, Vb[3][3], sb = 1.0;
        optri_status_t S;
        optri_points_out_t out = {};
        out.X_world = &X;
        out.err_px2 = &E;
        out.status = &S;
        out.covariance = &Vb;
        out.sigma_px = &sb;
        optri_options_t opt = optri_options_default();
        opt.sigma_px = sigma;
        double xa[4][2];
        to_array(x, xa);
        ck_assert_int_eq(optri_rig_triangulate_points(&rig, &opt, 1, xa, nullptr, &out), OPTRI_OK);
        ck_assert_int_eq(S, OPTRI_DEGENERATE);
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                ck_assert_msg(std::isnan(Vb[i][j]), "lean batch, sigma %g: V[%d][%d] = %g",
                              sigma, i, j, Vb[i][j]);
        ck_assert(std::isnan(sb));
    }
    // The same track with a third view is determined, and has a covariance.
    Points2 x3 = noisy_projections(rng, P, Xt, 0.5);
    x3[3] = Eigen::Vector2d(NAN, NAN);
    const optri_result_t r3 = triangulate(rig, optri_options_default(), x3);
    ck_assert_int_eq(r3.status, OPTRI_OK);
    double V[3][3];
    ck_assert_int_eq(optri_rig_covariance(&rig, &r3, 0.5, V, nullptr), OPTRI_OK);
    ck_assert(V[0][0] > 0.0);
}
END_TEST

/* Issue 21, point 2: sigma = 1e-300 gave a covariance of exactly 0 (sigma^2
 * underflows), sigma = 1e300 NaN (it overflows).  sigma has a range,
 * refused by name outside it; across it the covariance is sigma^2 times
 * the one of sigma = 1 (Eigen's, here), finite and positive at both ends. */
START_TEST(sigma_outside_its_range_is_refused_and_inside_it_scales_as_its_square)
{
    Rng rng(2102);
    const Config c = random_config(rng, OPTRI_MAX_VIEWS < 4 ? OPTRI_MAX_VIEWS : 4, Family::generic);
    optri_status_t st;
    const optri_rig_t rig = make_rig(c.P, OPTRI_DEFAULT_F0, &st);
    const optri_result_t r = triangulate(rig, optri_options_default(), c.x);
    ck_assert(st == OPTRI_OK && r.status == OPTRI_OK);
    const Eigen::Matrix3d ref1 = kcr(c.P, result_point(r), 1.0);
    double xa[OPTRI_MAX_VIEWS][2];
    to_array(c.x, xa);
    for (double sigma : {OPTRI_SIGMA_MIN, 1e-3, 1.0, 1e3, OPTRI_SIGMA_MAX}) {
        double V[3][3], s;
        ck_assert_int_eq(optri_rig_covariance(&rig, &r, sigma, V, &s), OPTRI_OK);
        ck_assert(s == sigma);
        for (int i = 0; i < 3; ++i)
            for (int j = 0; j < 3; ++j)
                ck_assert_msg(std::isfinite(V[i][j]) &&
                                  close(V[i][j], sigma * sigma * ref1(i, j), 1e-9,
                                        1e-12 * sigma * sigma * ref1.norm()),
                              "sigma %g: V[%d][%d] = %.17g, want %.17g", sigma, i, j, V[i][j],
                              sigma * sigma * ref1(i, j));
        ck_assert(V[0][0] > 0.0 && V[1][1] > 0.0 && V[2][2] > 0.0);
    }
    for (double sigma : {1e-300, 1e300, -1.0, static_cast<double>(INFINITY), 1e-7, 2e6}) {
        double V[3][3], s = 1.0;
        ck_assert_msg(optri_rig_covariance(&rig, &r, sigma, V, &s) == OPTRI_ERR_OPTION,
                      "sigma %g accepted", sigma);
        ck_assert(std::isnan(V[0][0]) && std::isnan(s));
        optri_options_t opt = optri_options_default();
        opt.sigma_px = sigma;
        ck_assert_int_eq(optri_options_check(&opt), OPTRI_OPTION_SIGMA_PX);
        double X[3];
        optri_points_out_t out = {};
        out.X_world = &X;
        ck_assert_int_eq(optri_rig_triangulate_points(&rig, &opt, 1, xa, nullptr, &out),
                         OPTRI_ERR_OPTION);
    }
}
END_TEST

int main(void)
{
    Suite *s = suite_create("covariance");
    TCase *tc = make_tcase("covariance");
    tcase_add_test(tc, n_view_error_is_chi_squared_with_2n_minus_3_degrees_of_freedom);
    tcase_add_test(tc, covariance_is_honest_with_the_true_and_the_estimated_sigma);
    tcase_add_test(tc, rig_covariance_of_a_result_matches_the_batch_and_refuses_bad_input);
    tcase_add_test(tc, track_in_two_views_of_one_centre_has_nan_covariance_and_degenerate_return);
    tcase_add_test(tc, sigma_outside_its_range_is_refused_and_inside_it_scales_as_its_square);
    suite_add_tcase(s, tc);
    return run_suite(s);
}
