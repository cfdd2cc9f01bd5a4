/*
 * correct3_test.cpp -- lib/src/correct3.c, the three-view optimal
 * correction in f0-normalised coordinates, for each of its solvers.  The
 * corrected points must lie on the trilinear variety -- checked without the
 * tensor: their three rays meet (Eigen's SVD of the eq. 40 rows) -- and
 * their distance to the data must be the optimum of the independent
 * multi-start Levenberg-Marquardt minimiser over the 3-D point.
 */
#include <cmath>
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

struct Triple {
    Config c;
    optri_rig_t rig;
    double x[3][2]; // normalised observations
};

Triple random_triple(Rng &rng, Family f, double lo, double hi)
{
    Triple t{random_config(rng, 3, f, lo, hi), {}, {}};
    optri_status_t st;
    t.rig = make_rig(t.c.P, OPTRI_DEFAULT_F0, &st);
    ck_assert_int_eq(st, OPTRI_OK);
    for (int k = 0; k < 3; ++k)
        t.x[k][0] = t.c.x[k].x() / t.rig.f0, t.x[k][1] = t.c.x[k].y() / t.rig.f0;
    return t;
}

// sigma_4 / sigma_1 of the six eq. 40 rows of the corrected points (pixel
// units): 0 when the rays meet.
double rays_miss(const std::vector<Mat34> &P, const double xh[3][2], double f0)
{
    Eigen::Matrix<double, 6, 4> A;
    for (int k = 0; k < 3; ++k) {
        const Eigen::RowVector4d a = xh[k][0] * f0 * P[k].row(2) - P[k].row(0);
        const Eigen::RowVector4d b = xh[k][1] * f0 * P[k].row(2) - P[k].row(1);
        A.row(2 * k) = a / a.norm();
        A.row(2 * k + 1) = b / b.norm();
    }
    Eigen::JacobiSVD<Eigen::Matrix<double, 6, 4>> svd(A);
    return svd.singularValues()(3) / svd.singularValues()(0);
}

} // namespace

START_TEST(each_solver_reaches_the_optimum_on_the_variety)
{
    Rng rng(121);
    const Family families[] = {Family::generic, Family::short_baseline, Family::collinear,
                               Family::skewed};
    double worst_gap[3] = {0, 0, 0}, worst_miss = 0.0;
    for (int t = 0; t < 400; ++t) {
        const Triple tr = random_triple(rng, families[t % 4], 0.1, 5.0);
        const OracleResult o = lm_oracle(tr.c.P, tr.c.x);
        for (int s = 0; s < kSolverCount; ++s) {
            const optri_options_t opt = options(OPTRI_METHOD_OPTIMAL, kSolvers[s]);
            double xh[3][2];
            int it = 0;
            const optri_status_t st = optri_correct3(tr.rig.T[0], tr.x, &opt, xh, &it);
            ck_assert_msg(st == OPTRI_OK, "trial %d, %s: %s", t, solver_name(kSolvers[s]),
                          optri_status_str(st));
            double E = 0.0;
            for (int k = 0; k < 3; ++k)
                E += std::pow(tr.x[k][0] - xh[k][0], 2) + std::pow(tr.x[k][1] - xh[k][1], 2);
            const double E_px2 = E * tr.rig.f0 * tr.rig.f0;
            ck_assert_msg(close(E_px2, o.E, 1e-8, 1e-14),
                          "trial %d, %s: E %.12g px^2, oracle %.12g", t, solver_name(kSolvers[s]),
                          E_px2, o.E);
            worst_gap[s] = std::fmax(worst_gap[s], (E_px2 - o.E) / o.E);
            const double miss = rays_miss(tr.c.P, xh, tr.rig.f0);
            ck_assert_msg(miss < 1e-9, "trial %d, %s: rays miss by %g", t, solver_name(kSolvers[s]),
                          miss);
            worst_miss = std::fmax(worst_miss, miss);
        }
    }
    printf("CORRECT3 400 triples: worst (E - E_oracle) / E_oracle paper %+.3g, normal %+.3g, "
           "fast %+.3g; worst ray miss %.3g\n",
           worst_gap[0], worst_gap[1], worst_gap[2], worst_miss);
}
END_TEST

START_TEST(noise_free_points_need_no_correction)
{
    Rng rng(122);
    for (int t = 0; t < 100; ++t) {
        const Triple tr = random_triple(rng, Family::generic, 1, 1);
        const Points2 clean = project_all(tr.c.P, tr.c.X_true);
        double x[3][2];
        for (int k = 0; k < 3; ++k)
            x[k][0] = clean[k].x() / tr.rig.f0, x[k][1] = clean[k].y() / tr.rig.f0;
        for (int s = 0; s < kSolverCount; ++s) {
            const optri_options_t opt = options(OPTRI_METHOD_OPTIMAL, kSolvers[s]);
            double xh[3][2];
            int it;
            ck_assert_int_eq(optri_correct3(tr.rig.T[0], x, &opt, xh, &it), OPTRI_OK);
            for (int k = 0; k < 3; ++k)
                ck_assert(std::fabs(xh[k][0] - x[k][0]) < 1e-13 &&
                          std::fabs(xh[k][1] - x[k][1]) < 1e-13);
        }
    }
}
END_TEST

START_TEST(the_iteration_cap_is_reported_not_converged)
{
    Rng rng(123);
    for (int t = 0; t < 50; ++t) {
        const Triple tr = random_triple(rng, Family::generic, 1.0, 5.0);
        for (int s = 0; s < kSolverCount; ++s) {
            optri_options_t opt = options(OPTRI_METHOD_OPTIMAL, kSolvers[s]);
            opt.max_iterations = 1;
            double xh[3][2];
            int it = 0;
            ck_assert_int_eq(optri_correct3(tr.rig.T[0], tr.x, &opt, xh, &it), OPTRI_NOT_CONVERGED);
            ck_assert_int_eq(it, 1);
        }
    }
}
END_TEST

START_TEST(points_on_the_singular_line_of_the_variety_are_their_own_correction)
{
    // Forward motion along the optical axis: every epipole is the principal
    // point, and a point on the axis images there in all three views.  The
    // rays are one line and the trilinear variety is singular there (J has
    // rank < 3), but the data satisfy every F_pq: their correction is
    // themselves (whether the point is fixed is the policy's question, and
    // it says degenerate: edge_geometry_test).  The same for a point on the
    // line of views 0 and 1 only, which view 2 sees from the side.
    const Eigen::Matrix3d K = intrinsic_matrix(Intrinsics());
    for (int side = 0; side < 2; ++side) {
        std::vector<Mat34> P;
        for (double z : {0.0, 1.0, 2.5})
            P.push_back(camera_matrix(K, Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, z)));
        if (side)
            P[2] = look_at_camera(Intrinsics(), Eigen::Vector3d(3, 0, 5), Eigen::Vector3d(0, 0, 10),
                                  Eigen::Vector3d(0, -1, 0));
        optri_status_t st;
        const optri_rig_t rig = make_rig(P, OPTRI_DEFAULT_F0, &st);
        ck_assert_int_eq(st, OPTRI_OK);
        double x[3][2];
        for (int k = 0; k < 3; ++k) {
            const Eigen::Vector2d e = project(P[k], Eigen::Vector3d(0, 0, 10));
            x[k][0] = e.x() / rig.f0, x[k][1] = e.y() / rig.f0;
        }
        for (int s = 0; s < kSolverCount; ++s) {
            const optri_options_t opt = options(OPTRI_METHOD_OPTIMAL, kSolvers[s]);
            double xh[3][2];
            int it = -1;
            const optri_status_t got = optri_correct3(rig.T[0], x, &opt, xh, &it);
            ck_assert_msg(got == OPTRI_OK && it == 0, "%s, side view %d: %s after %d",
                          solver_name(kSolvers[s]), side, optri_status_str(got), it);
            for (int k = 0; k < 3; ++k)
                ck_assert(xh[k][0] == x[k][0] && xh[k][1] == x[k][1]);
        }
    }
}
END_TEST

int main()
{
    Suite *s = suite_create("correct3");
    TCase *tc = make_tcase("correct3");
    tcase_add_test(tc, each_solver_reaches_the_optimum_on_the_variety);
    tcase_add_test(tc, noise_free_points_need_no_correction);
    tcase_add_test(tc, the_iteration_cap_is_reported_not_converged);
    tcase_add_test(tc, points_on_the_singular_line_of_the_variety_are_their_own_correction);
    suite_add_tcase(s, tc);
    return run_suite(s);
}
