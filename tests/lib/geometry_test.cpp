/*
 * geometry_test.cpp -- the fundamental matrix, the trifocal tensor and the
 * trilinear residual and Jacobian (optri/geometry.h), against Eigen
 * constructions, OpenCV's eight-point algorithm and finite differences.
 */
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <Eigen/Dense>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "camera.h"
#include "optri/geometry.h"
#include "random.h"
#include "scenes.h"

// Last: check.h defines macros that clash with the C++ library.
#include "check_util.h"

using namespace optri_test;

namespace
{

const double kF0 = 600.0;

typedef double Tensor[3][3][3];

// The families that give well-defined tensors (no coincident centres).
const Family kFamilies[] = {Family::generic, Family::collinear, Family::skewed,
                            Family::short_baseline, Family::trifocal_plane};

Config rig_for(Rng &rng, int i, int n_views)
{
    return random_config(rng, n_views, kFamilies[i % 5]);
}

// (x/f0, y/f0, 1)
Eigen::Vector3d normalised_point(const Eigen::Vector2d &p)
{
    return Eigen::Vector3d(p(0) / kF0, p(1) / kF0, 1.0);
}

double tensor_norm(const Tensor T)
{
    double s = 0.0;
    for (int i = 0; i < 27; ++i)
        s += T[i / 9][(i / 3) % 3][i % 3] * T[i / 9][(i / 3) % 3][i % 3];
    return std::sqrt(s);
}

// Eq. 43 directly with Eigen determinants.
void eigen_trifocal(const Mat34 &P0, const Mat34 &P1, const Mat34 &P2, Tensor T)
{
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            for (int k = 0; k < 3; ++k) {
                Eigen::Matrix4d M;
                M.row(0) = P0.row((i + 1) % 3);
                M.row(1) = P0.row((i + 2) % 3);
                M.row(2) = P1.row(j);
                M.row(3) = P2.row(k);
                T[i][j][k] = M.determinant();
            }
    double n = tensor_norm(T);
    for (int i = 0; i < 27; ++i)
        T[i / 9][(i / 3) % 3][i % 3] /= n;
}

// [x1]_x (sum_i x0^i T_i) [x2]_x, with (T_i)_{lm} = T[i][l][m].
Eigen::Matrix3d eigen_trilinear(const Tensor T, const Eigen::Vector3d &x0,
                                const Eigen::Vector3d &x1, const Eigen::Vector3d &x2)
{
    Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
    for (int i = 0; i < 3; ++i)
        for (int l = 0; l < 3; ++l)
            for (int m = 0; m < 3; ++m)
                S(l, m) += x0(i) * T[i][l][m];
    return cross_matrix(x1) * S * cross_matrix(x2);
}

Eigen::Matrix3d optri_F(const Tensor T, const Eigen::Vector3d &x0, const Eigen::Vector3d &x1,
                        const Eigen::Vector3d &x2)
{
    double a[3] = {x0(0), x0(1), x0(2)}, b[3] = {x1(0), x1(1), x1(2)}, c[3] = {x2(0), x2(1), x2(2)};
    double F[3][3];
    optri_trilinear(T, a, b, c, F);
    Eigen::Matrix3d M;
    for (int p = 0; p < 3; ++p)
        for (int q = 0; q < 3; ++q)
            M(p, q) = F[p][q];
    return M;
}

Eigen::Matrix3d to_matrix(const double F[3][3])
{
    Eigen::Matrix3d M;
    for (int p = 0; p < 3; ++p)
        for (int q = 0; q < 3; ++q)
            M(p, q) = F[p][q];
    return M;
}

// Distance between two unit-norm objects defined up to sign.
double up_to_sign(const Eigen::MatrixXd &A, const Eigen::MatrixXd &B)
{
    return std::min((A - B).norm(), (A + B).norm());
}

bool optri_trifocal_of(const std::vector<Mat34> &P, Tensor T)
{
    double a[3][4], b[3][4], c[3][4];
    to_array(P[0], a);
    to_array(P[1], b);
    to_array(P[2], c);
    return optri_trifocal(a, b, c, T) == OPTRI_OK;
}

Eigen::Matrix3d optri_fundamental_of(const Mat34 &P0, const Mat34 &P1, optri_status_t *st)
{
    double a[3][4], b[3][4], F[3][3];
    to_array(P0, a);
    to_array(P1, b);
    *st = optri_fundamental(a, b, F);
    return to_matrix(F);
}

std::vector<Mat34> normalised(const std::vector<Mat34> &P)
{
    std::vector<Mat34> Q;
    for (const Mat34 &Pk : P)
        Q.push_back(normalised_camera(Pk, kF0));
    return Q;
}

} // namespace

START_TEST(trifocal_tensor_matches_eq43_determinants_built_with_eigen)
{
    Rng rng(101);
    double worst = 0.0;
    for (int i = 0; i < 300; ++i) {
        Config c = rig_for(rng, i, 3);
        std::vector<Mat34> P = normalised(c.P);
        Tensor T, Te;
        ck_assert_msg(optri_trifocal_of(P, T), "optri_trifocal failed on rig %d", i);
        ck_assert_msg(std::fabs(tensor_norm(T) - 1.0) < 1e-14, "T not unit norm on rig %d", i);
        eigen_trifocal(P[0], P[1], P[2], Te);
        Eigen::Map<Eigen::VectorXd> a(&T[0][0][0], 27), b(&Te[0][0][0], 27);
        double d = up_to_sign(a, b);
        worst = std::max(worst, d);
        ck_assert_msg(d < 1e-12, "rig %d: |T - T_eigen| = %.3g", i, d);
    }
    printf("geometry: worst |T - T_eigen| over 300 rigs = %.3g\n", worst);
}
END_TEST

START_TEST(trilinear_residual_equals_cross_product_form_up_to_one_sign)
{
    // Any tensor and any points: this pins down the formula, not geometry.
    Rng rng(102);
    int sign = 0;
    for (int i = 0; i < 500; ++i) {
        Tensor T;
        for (int j = 0; j < 27; ++j)
            T[j / 9][(j / 3) % 3][j % 3] = rng.normal();
        Eigen::Vector3d x0 = rng.in_cube(1.5), x1 = rng.in_cube(1.5), x2 = rng.in_cube(1.5);
        Eigen::Matrix3d F = optri_F(T, x0, x1, x2);
        Eigen::Matrix3d G = eigen_trilinear(T, x0, x1, x2);
        double scale = tensor_norm(T) * x0.norm() * x1.norm() * x2.norm();
        int s = (F - G).norm() <= (F + G).norm() ? 1 : -1;
        if (sign == 0)
            sign = s;
        ck_assert_msg(s == sign, "case %d: the sign relative to [x1]x T [x2]x changed", i);
        ck_assert_msg((F - s * G).norm() <= 1e-14 * scale, "case %d: |F -+ G| = %.3g (scale %.3g)",
                      i, (F - s * G).norm(), scale);
    }
}
END_TEST

START_TEST(trilinear_residuals_vanish_for_exact_projections)
{
    Rng rng(103);
    double worst_norm = 0.0, worst_pix = 0.0;
    for (int i = 0; i < 500; ++i) {
        Config c = rig_for(rng, i, 3);
        Points2 x = project_all(c.P, c.X_true);
        // Normalised matrices and (x/f0, y/f0, 1), as the rig holds them.
        Tensor T;
        ck_assert(optri_trifocal_of(normalised(c.P), T));
        Eigen::Vector3d a = normalised_point(x[0]), b = normalised_point(x[1]),
                        d = normalised_point(x[2]);
        double r = optri_F(T, a, b, d).cwiseAbs().maxCoeff() / (a.norm() * b.norm() * d.norm());
        worst_norm = std::max(worst_norm, r);
        ck_assert_msg(r < 1e-12, "rig %d (%s): max|F_pq| = %.3g relative", i,
                      family_name(kFamilies[i % 5]), r);
        // Pixel matrices and pixel points: the same relation at another scale.
        Tensor Tp;
        ck_assert(optri_trifocal_of(c.P, Tp));
        Eigen::Vector3d ap(x[0](0), x[0](1), 1.0), bp(x[1](0), x[1](1), 1.0),
            dp(x[2](0), x[2](1), 1.0);
        double rp =
            optri_F(Tp, ap, bp, dp).cwiseAbs().maxCoeff() / (ap.norm() * bp.norm() * dp.norm());
        worst_pix = std::max(worst_pix, rp);
        ck_assert_msg(rp < 1e-10, "rig %d (%s): pixel max|F_pq| = %.3g relative", i,
                      family_name(kFamilies[i % 5]), rp);
    }
    printf("geometry: worst relative trilinear residual, exact points: %.3g (normalised), "
           "%.3g (pixels)\n",
           worst_norm, worst_pix);
}
END_TEST

START_TEST(trilinear_residuals_are_clearly_nonzero_for_non_corresponding_points)
{
    Rng rng(104);
    double smallest = 1e300;
    for (int i = 0; i < 500; ++i) {
        Config c = rig_for(rng, i, 3);
        Points2 x = project_all(c.P, c.X_true);
        Tensor T;
        ck_assert(optri_trifocal_of(normalised(c.P), T));
        // Move one of the three points (cycling) 20 px in a random direction.
        int v = i % 3;
        double phi = rng.uniform(0.0, 2.0 * M_PI);
        x[v] += 20.0 * Eigen::Vector2d(std::cos(phi), std::sin(phi));
        Eigen::Vector3d a = normalised_point(x[0]), b = normalised_point(x[1]),
                        d = normalised_point(x[2]);
        double r = optri_F(T, a, b, d).cwiseAbs().maxCoeff() / (a.norm() * b.norm() * d.norm());
        smallest = std::min(smallest, r);
        // Six orders of magnitude above the exact case's bound.
        ck_assert_msg(r > 1e-6, "rig %d (%s), view %d moved: max|F_pq| only %.3g", i,
                      family_name(kFamilies[i % 5]), v, r);
    }
    printf("geometry: smallest relative trilinear residual, points moved 20 px: %.3g\n", smallest);
}
END_TEST

START_TEST(trilinear_jacobian_matches_central_finite_differences)
{
    Rng rng(105);
    double worst = 0.0;
    for (int i = 0; i < 300; ++i) {
        Config c = rig_for(rng, i, 3);
        Tensor T;
        ck_assert(optri_trifocal_of(normalised(c.P), T));
        // Noisy, so that F itself is not zero.
        double x[3][3];
        for (int k = 0; k < 3; ++k) {
            x[k][0] = c.x[k](0) / kF0;
            x[k][1] = c.x[k](1) / kF0;
            x[k][2] = 1.0;
        }
        double J[9][6];
        optri_trilinear_jacobian(T, x[0], x[1], x[2], J);
        const double h = 1e-4;
        for (int col = 0; col < 6; ++col) {
            double xp[3][3], xm[3][3];
            std::copy(&x[0][0], &x[0][0] + 9, &xp[0][0]);
            std::copy(&x[0][0], &x[0][0] + 9, &xm[0][0]);
            xp[col / 2][col % 2] += h;
            xm[col / 2][col % 2] -= h;
            double Fp[3][3], Fm[3][3];
            optri_trilinear(T, xp[0], xp[1], xp[2], Fp);
            optri_trilinear(T, xm[0], xm[1], xm[2], Fm);
            for (int row = 0; row < 9; ++row) {
                // F is linear in each coordinate, so the central difference
                // is exact up to rounding (about eps |F| / h).
                double fd = (Fp[row / 3][row % 3] - Fm[row / 3][row % 3]) / (2.0 * h);
                double err = std::fabs(fd - J[row][col]);
                worst = std::max(worst, err);
                ck_assert_msg(err < 1e-9, "rig %d, dF_%d/dx_%d: J = %.15g, FD = %.15g", i, row, col,
                              J[row][col], fd);
            }
        }
    }
    printf("geometry: worst |J - finite difference| = %.3g\n", worst);
}
END_TEST

START_TEST(fundamental_matrix_satisfies_x0_F_x1_for_exact_projections)
{
    Rng rng(106);
    double worst = 0.0, smallest_moved = 1e300;
    for (int i = 0; i < 500; ++i) {
        Config c = rig_for(rng, i, 2);
        optri_status_t st;
        Eigen::Matrix3d F = optri_fundamental_of(normalised_camera(c.P[0], kF0),
                                                 normalised_camera(c.P[1], kF0), &st);
        ck_assert_int_eq(st, OPTRI_OK);
        ck_assert_msg(std::fabs(F.norm() - 1.0) < 1e-14, "F not unit norm");
        Points2 x = project_all(c.P, c.X_true);
        Eigen::Vector3d a = normalised_point(x[0]), b = normalised_point(x[1]);
        double r = std::fabs(a.dot(F * b)) / (a.norm() * b.norm());
        worst = std::max(worst, r);
        ck_assert_msg(r < 1e-12, "rig %d (%s): |x0^T F x1| = %.3g relative", i,
                      family_name(kFamilies[i % 5]), r);
        // 20 px off the epipolar line of x0 in view 1.
        Eigen::Vector3d l = F.transpose() * a; // the line x1 must lie on
        Eigen::Vector2d nrm = l.head<2>().normalized();
        Eigen::Vector3d bm = normalised_point(x[1] + 20.0 * nrm);
        double rm = std::fabs(a.dot(F * bm)) / (a.norm() * bm.norm());
        smallest_moved = std::min(smallest_moved, rm);
        ck_assert_msg(rm > 1e-6, "rig %d: moved 20 px off the line, |x0^T F x1| only %.3g", i, rm);
    }
    printf("geometry: worst relative |x0^T F x1| = %.3g (exact), smallest %.3g (20 px off)\n",
           worst, smallest_moved);
}
END_TEST

START_TEST(fundamental_matrix_matches_eigen_pseudo_inverse_construction)
{
    Rng rng(107);
    for (int i = 0; i < 500; ++i) {
        Config c = rig_for(rng, i, 2);
        for (int pixel = 0; pixel < 2; ++pixel) {
            Mat34 A = pixel ? c.P[0] : normalised_camera(c.P[0], kF0);
            Mat34 B = pixel ? c.P[1] : normalised_camera(c.P[1], kF0);
            optri_status_t st;
            Eigen::Matrix3d F = optri_fundamental_of(A, B, &st);
            ck_assert_int_eq(st, OPTRI_OK);
            Eigen::Matrix3d G = fundamental_matrix(A, B);
            double d = up_to_sign(F, G);
            ck_assert_msg(d < 1e-9, "rig %d (%s, %s): |F - F_eigen| = %.3g", i,
                          family_name(kFamilies[i % 5]), pixel ? "pixel" : "normalised", d);
            // Swapping the views transposes F (the convention is x0^T F x1).
            Eigen::Matrix3d Fs = optri_fundamental_of(B, A, &st);
            ck_assert_msg(up_to_sign(Fs, F.transpose()) < 1e-12, "rig %d: F(P1,P0) != F^T", i);
        }
    }
}
END_TEST

START_TEST(fundamental_matrix_matches_opencv_eight_point_transposed)
{
    // cv::findFundamentalMat returns G with x1^T G x0 = 0: optri's F is G^T.
    Rng rng(108);
    for (int i = 0; i < 100; ++i) {
        Config c = random_config(rng, 2, Family::generic);
        std::vector<cv::Point2d> p0, p1;
        for (int j = 0; j < 40; ++j) {
            Eigen::Vector3d X = rng.in_cube(1.0);
            Eigen::Vector2d a = project(c.P[0], X), b = project(c.P[1], X);
            p0.emplace_back(a(0), a(1));
            p1.emplace_back(b(0), b(1));
        }
        cv::Mat G = cv::findFundamentalMat(p0, p1, cv::FM_8POINT);
        ck_assert_msg(G.rows == 3 && G.cols == 3, "OpenCV found no F on rig %d", i);
        Eigen::Matrix3d Gt;
        for (int r = 0; r < 3; ++r)
            for (int s = 0; s < 3; ++s)
                Gt(r, s) = G.at<double>(s, r);
        Gt /= Gt.norm();
        optri_status_t st;
        Eigen::Matrix3d F = optri_fundamental_of(c.P[0], c.P[1], &st);
        ck_assert_int_eq(st, OPTRI_OK);
        // The eight-point estimate from exact pixel data is good to ~1e-8.
        double d = up_to_sign(F, Gt);
        ck_assert_msg(d < 1e-6, "rig %d: |F - G^T| = %.3g", i, d);
    }
}
END_TEST

START_TEST(fundamental_matrix_of_normalised_cameras_is_D_F_pix_D)
{
    // geometry.h works on whatever matrices it is given: F_norm ~ D F_pix D
    // with D = diag(f0, f0, 1).
    Rng rng(109);
    Eigen::Matrix3d D = Eigen::Vector3d(kF0, kF0, 1.0).asDiagonal();
    for (int i = 0; i < 200; ++i) {
        Config c = rig_for(rng, i, 2);
        optri_status_t st;
        Eigen::Matrix3d Fp = optri_fundamental_of(c.P[0], c.P[1], &st);
        Eigen::Matrix3d Fn = optri_fundamental_of(normalised_camera(c.P[0], kF0),
                                                  normalised_camera(c.P[1], kF0), &st);
        Eigen::Matrix3d G = D * Fp * D;
        G /= G.norm();
        ck_assert_msg(up_to_sign(Fn, G) < 1e-9, "rig %d: |F_norm - D F_pix D| = %.3g", i,
                      up_to_sign(Fn, G));
    }
}
END_TEST

int main(void)
{
    Suite *s = suite_create("geometry");
    TCase *tc = make_tcase("geometry");
    tcase_add_test(tc, trifocal_tensor_matches_eq43_determinants_built_with_eigen);
    tcase_add_test(tc, trilinear_residual_equals_cross_product_form_up_to_one_sign);
    tcase_add_test(tc, trilinear_residuals_vanish_for_exact_projections);
    tcase_add_test(tc, trilinear_residuals_are_clearly_nonzero_for_non_corresponding_points);
    tcase_add_test(tc, trilinear_jacobian_matches_central_finite_differences);
    tcase_add_test(tc, fundamental_matrix_satisfies_x0_F_x1_for_exact_projections);
    tcase_add_test(tc, fundamental_matrix_matches_eigen_pseudo_inverse_construction);
    tcase_add_test(tc, fundamental_matrix_matches_opencv_eight_point_transposed);
    tcase_add_test(tc, fundamental_matrix_of_normalised_cameras_is_D_F_pix_D);
    suite_add_tcase(s, tc);
    return run_suite(s);
}
