/*
 * correctN_test.cpp -- lib/src/correctN.c, the paper's N-view correction:
 * the trilinear constraints of the consecutive triplets, stacked, solved
 * with the rank-(2n - 3) generalised inverse by the SVD (PAPER) or the
 * normal equations (NORMAL).  The corrected points must lie on the
 * variety -- checked without the tensors: their n rays meet (Eigen's SVD
 * of the eq. 40 rows) -- and their distance to the data must be the
 * optimum of the independent multi-start Levenberg-Marquardt minimiser.
 */
#include <cmath>
#include <cstdio>
#include <vector>

#include <Eigen/Dense>

#include "camera.h"
#include "correct.h"
#include "lm_oracle.h"
#include "optri/optri.h"
#include "optri_calls.h"
#include "random.h"
#include "scenes.h"

#include "check_util.h"

using namespace optri_test;

namespace
{

const optri_solver_t kProjection[] = {OPTRI_SOLVER_PAPER, OPTRI_SOLVER_NORMAL};

struct Problem {
    Config c;
    optri_rig_t rig;
    int n;
    double x[OPTRI_MAX_VIEWS][2]; // normalised observations
};

Problem random_problem(Rng &rng, int n, Family f, double lo, double hi)
{
    Problem p{random_config(rng, n, f, lo, hi), {}, n, {}};
    optri_status_t st;
    p.rig = make_rig(p.c.P, OPTRI_DEFAULT_F0, &st);
    ck_assert_int_eq(st, OPTRI_OK);
    normalised_points(p.rig, p.c.x, p.x);
    return p;
}

struct Correction {
    optri_status_t st;
    double xh[OPTRI_MAX_VIEWS][2];
    int iters = 0;
    double E_px2; // sum_k |x_k - xh_k|^2, pixels^2
};

Correction correct(const Problem &p, const double x[][2], optri_solver_t solver,
                   int max_iterations = 0)
{
    optri_options_t opt = options(OPTRI_METHOD_OPTIMAL, solver);
    if (max_iterations > 0)
        opt.max_iterations = max_iterations;
    Correction r;
    r.st = optri_correctN(p.n, (const double(*)[3][3][3])p.rig.T, x, &opt, r.xh, &r.iters);
    double E = 0.0;
    for (int k = 0; k < p.n; ++k)
        E += std::pow(x[k][0] - r.xh[k][0], 2) + std::pow(x[k][1] - r.xh[k][1], 2);
    r.E_px2 = E * p.rig.f0 * p.rig.f0;
    return r;
}

// sigma_4 / sigma_1 of the 2n unit eq. 40 rows of the corrected points
// (pixel units): 0 when the n rays meet.
double rays_miss(const std::vector<Mat34> &P, const double xh[][2], double f0)
{
    const int n = static_cast<int>(P.size());
    Eigen::MatrixXd A(2 * n, 4);
    for (int k = 0; k < n; ++k) {
        const Eigen::RowVector4d a = xh[k][0] * f0 * P[k].row(2) - P[k].row(0);
        const Eigen::RowVector4d b = xh[k][1] * f0 * P[k].row(2) - P[k].row(1);
        A.row(2 * k) = a / a.norm();
        A.row(2 * k + 1) = b / b.norm();
    }
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(A);
    return svd.singularValues()(3) / svd.singularValues()(0);
}

} // namespace

START_TEST(each_projection_solver_reaches_the_optimum_on_the_variety)
{
    Rng rng(1621);
    const Family families[] = {Family::generic, Family::short_baseline, Family::skewed};
    const int trials = 240;
    double worst_gap[2] = {0, 0}, worst_miss = 0.0;
    for (int t = 0; t < trials; ++t) {
        const int n = 4 + t % 5;
        const Problem p = random_problem(rng, n, families[t % 3], 0.1, 2.0);
        const OracleResult o = lm_oracle(p.c.P, p.c.x);
        for (int s = 0; s < 2; ++s) {
            const Correction r = correct(p, p.x, kProjection[s]);
            ck_assert_msg(r.st == OPTRI_OK, "trial %d, %d views, %s: %s", t, n,
                          solver_name(kProjection[s]), optri_status_str(r.st));
            ck_assert_msg(close(r.E_px2, o.E, 1e-8, 1e-14),
                          "trial %d, %d views, %s: E %.12g px^2, oracle %.12g", t, n,
                          solver_name(kProjection[s]), r.E_px2, o.E);
            worst_gap[s] = std::fmax(worst_gap[s], (r.E_px2 - o.E) / o.E);
            const double miss = rays_miss(p.c.P, r.xh, p.rig.f0);
            ck_assert_msg(miss < 1e-9, "trial %d, %s: rays miss by %g", t,
                          solver_name(kProjection[s]), miss);
            worst_miss = std::fmax(worst_miss, miss);
        }
    }
    printf("CORRECTN %d problems of 4 .. 8 views: worst (E - E_oracle) / E_oracle paper %+.3g, "
           "normal %+.3g; worst ray miss %.3g\n",
           trials, worst_gap[0], worst_gap[1], worst_miss);
}
END_TEST

START_TEST(noise_free_points_need_no_correction)
{
    Rng rng(1622);
    for (int t = 0; t < 60; ++t) {
        const Problem p = random_problem(rng, 4 + t % 5, Family::generic, 1, 1);
        double x[OPTRI_MAX_VIEWS][2];
        normalised_points(p.rig, project_all(p.c.P, p.c.X_true), x);
        for (int s = 0; s < 2; ++s) {
            const Correction r = correct(p, x, kProjection[s]);
            ck_assert_int_eq(r.st, OPTRI_OK);
            for (int k = 0; k < p.n; ++k)
                ck_assert(std::fabs(r.xh[k][0] - x[k][0]) < 1e-13 &&
                          std::fabs(r.xh[k][1] - x[k][1]) < 1e-13);
        }
    }
}
END_TEST

START_TEST(the_iteration_cap_is_reported_not_converged)
{
    Rng rng(1623);
    for (int t = 0; t < 40; ++t) {
        const Problem p = random_problem(rng, 4 + t % 3, Family::generic, 1.0, 5.0);
        for (int s = 0; s < 2; ++s) {
            const Correction r = correct(p, p.x, kProjection[s], 1);
            ck_assert_int_eq(r.st, OPTRI_NOT_CONVERGED);
            ck_assert_int_eq(r.iters, 1);
        }
    }
}
END_TEST

START_TEST(fewer_than_four_views_are_a_size_error)
{
    // Three views are correct3.c's; the stacked form starts at four.
    Rng rng(1624);
    const Problem p = random_problem(rng, 4, Family::generic, 1.0, 1.0);
    Problem q = p;
    q.n = 3;
    const Correction r = correct(q, q.x, OPTRI_SOLVER_PAPER);
    ck_assert_int_eq(r.st, OPTRI_ERR_SIZE);
    ck_assert_int_eq(r.iters, 0);
}
END_TEST

int main()
{
    Suite *s = suite_create("correctN");
    TCase *tc = make_tcase("core");
    tcase_add_test(tc, each_projection_solver_reaches_the_optimum_on_the_variety);
    tcase_add_test(tc, noise_free_points_need_no_correction);
    tcase_add_test(tc, the_iteration_cap_is_reported_not_converged);
    tcase_add_test(tc, fewer_than_four_views_are_a_size_error);
    suite_add_tcase(s, tc);
    return run_suite(s);
}
