/*
 * reconstruct_test.cpp -- lib/src/reconstruct.c: the 3-D point from image
 * points (eq. 40 by SVD, and the closed-form two-ray intersection), the
 * projection and its error, the Gauss-Newton polish, and the depth votes
 * of cheirality (optri_depth_votes(), read by point_status.c's
 * optri_cheirality()).
 * Oracles: Eigen's JacobiSVD DLT (camera.cpp), cv::triangulatePoints, the
 * multi-start Levenberg-Marquardt minimiser (lm_oracle.cpp).
 */
#include <cmath>
#include <vector>

#include <Eigen/Dense>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include "camera.h"
#include "lm_oracle.h"
#include "point_status.h"
#include "random.h"
#include "reconstruct.h"
#include "scenes.h"

#include "check_util.h"

using namespace optri_test;

namespace
{

void arrays(const std::vector<Mat34> &P, const Points2 &x, double Pa[][3][4], double xa[][2])
{
    to_array(P, Pa);
    to_array(x, xa);
}

// The unit homogeneous centre of P (Eigen's SVD), as optri_intersect2()
// takes it.
Eigen::Vector4d centre(const Mat34 &P)
{
    return camera_centre_h(P);
}

Eigen::Vector4d vec(const double Xh[4])
{
    return Eigen::Vector4d(Xh[0], Xh[1], Xh[2], Xh[3]);
}

// Xh and Yh are the same projective point: unit vectors equal up to sign.
double projective_distance(const Eigen::Vector4d &X, const Eigen::Vector4d &Y)
{
    return std::fmin((X.normalized() - Y.normalized()).norm(),
                     (X.normalized() + Y.normalized()).norm());
}

/* Three cameras on the z axis at z = 0, 1, 2, each looking along +z: the
 * depth of a point in camera k is z - k. */
void z_axis_cameras(double Pa[3][3][4])
{
    const Eigen::Matrix3d K = intrinsic_matrix(Intrinsics());
    std::vector<Mat34> P;
    for (double z : {0.0, 1.0, 2.0})
        P.push_back(camera_matrix(K, Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, z)));
    to_array(P, Pa);
}

} // namespace

START_TEST(dlt_with_normalised_rows_is_the_svd_solution_and_without_is_opencvs)
{
    Rng rng(101);
    for (int t = 0; t < 300; ++t) {
        const int n = 2 + t % 4;
        const Config c = random_config(rng, n, Family::generic, 0.5, 3.0);
        double P[OPTRI_MAX_VIEWS][3][4], x[OPTRI_MAX_VIEWS][2], Xh[4];
        arrays(c.P, c.x, P, x);
        ck_assert_int_eq(optri_dlt(n, P, x, 1, Xh), OPTRI_OK);
        ck_assert_msg(std::fabs(vec(Xh).norm() - 1.0) < 1e-14 && Xh[3] >= 0.0, "not unit, w >= 0");
        ck_assert_msg(projective_distance(vec(Xh), triangulate_dlt(c.P, c.x)) < 1e-9,
                      "trial %d: %g from Eigen's DLT", t,
                      projective_distance(vec(Xh), triangulate_dlt(c.P, c.x)));
        if (n == 2) {
            // Rows as given: cv::triangulatePoints.
            cv::Mat P0(3, 4, CV_64F), P1(3, 4, CV_64F), a(2, 1, CV_64F), b(2, 1, CV_64F), h;
            for (int r = 0; r < 3; ++r)
                for (int col = 0; col < 4; ++col) {
                    P0.at<double>(r, col) = c.P[0](r, col);
                    P1.at<double>(r, col) = c.P[1](r, col);
                }
            a.at<double>(0) = x[0][0], a.at<double>(1) = x[0][1];
            b.at<double>(0) = x[1][0], b.at<double>(1) = x[1][1];
            cv::triangulatePoints(P0, P1, a, b, h);
            ck_assert_int_eq(optri_dlt(2, P, x, 0, Xh), OPTRI_OK);
            const Eigen::Vector4d cvX(h.at<double>(0), h.at<double>(1), h.at<double>(2),
                                      h.at<double>(3));
            ck_assert_msg(projective_distance(vec(Xh), cvX) < 1e-9, "trial %d: %g from OpenCV", t,
                          projective_distance(vec(Xh), cvX));
        }
    }
}
END_TEST

START_TEST(dlt_of_one_ray_twice_is_degenerate)
{
    const Config c = [] {
        Rng rng(102);
        return random_config(rng, 2, Family::generic, 0.1, 0.1);
    }();
    std::vector<Mat34> P = {c.P[0], c.P[0]};
    Points2 x = {c.x[0], c.x[0]};
    double Pa[2][3][4], xa[2][2], Xh[4];
    arrays(P, x, Pa, xa);
    ck_assert_int_eq(optri_dlt(2, Pa, xa, 1, Xh), OPTRI_DEGENERATE);
}
END_TEST

START_TEST(two_consistent_rays_meet_where_the_closed_form_says)
{
    Rng rng(103);
    for (int t = 0; t < 1000; ++t) {
        const Config c = random_config(rng, 2, t % 2 ? Family::generic : Family::short_baseline);
        const Points2 x = project_all(c.P, c.X_true); // consistent: noise-free
        double P[2][3][4], xa[2][2], Xh[4];
        arrays(c.P, x, P, xa);
        const double cond = optri_intersect2(P[0], centre(c.P[0]).data(), P[1], xa[0], xa[1], Xh);
        ck_assert_msg(cond > 0.0 && cond <= 1.0 + 1e-12, "trial %d: conditioning %g", t, cond);
        ck_assert_msg(std::fabs(vec(Xh).norm() - 1.0) < 1e-14 && Xh[3] >= 0.0, "not unit, w >= 0");
        const Eigen::Vector3d X = vec(Xh).head<3>() / Xh[3];
        ck_assert_msg((X - c.X_true).norm() < 1e-6 * c.X_true.norm() / cond,
                      "trial %d: off by %g (conditioning %g)", t, (X - c.X_true).norm(), cond);
    }
    // One ray twice: the planes span no point; the conditioning says so
    // (it is rounding, of order eps, not exactly 0: the minors cancel only
    // to rounding).
    const Config c = random_config(rng, 2, Family::generic);
    double P[2][3][4], xa[2][2], Xh[4];
    arrays({c.P[0], c.P[0]}, {c.x[0], c.x[0]}, P, xa);
    const double cond = optri_intersect2(P[0], centre(c.P[0]).data(), P[1], xa[0], xa[1], Xh);
    ck_assert_msg(cond < 1e-7, "one ray twice: conditioning %g", cond);
}
END_TEST

/* Two rays at an angle of 1e-2 .. 1e-9 rad: the point is found on ray 0 to
 * rounding whatever the angle (its projection into view 0 is the
 * observation), and the conditioning returned is that angle's sine. */
START_TEST(intersection_stays_on_ray_0_however_narrow_the_angle)
{
    Rng rng(105);
    for (int t = 0; t < 400; ++t) {
        Intrinsics in;
        const Eigen::Vector3d C0 = rng.in_cube(1.0), w = rng.unit_vector();
        const Eigen::Vector3d up = w.unitOrthogonal(), side = up.cross(w);
        const double angle = std::pow(10.0, -2.0 - 7.0 * rng.uniform());
        const Eigen::Vector3d X = C0 + rng.uniform(2.0, 10.0) * w;
        // Camera 1 sees X at the given angle to camera 0's ray.
        const double r = (X - C0).norm();
        const Eigen::Vector3d C1 = X - r * (std::cos(angle) * w + std::sin(angle) * side);
        const std::vector<Mat34> P = {look_at_camera(in, C0, X, up), look_at_camera(in, C1, X, up)};
        const Points2 x = project_all(P, X);
        double Pa[2][3][4], xa[2][2], Xh[4];
        arrays(P, x, Pa, xa);
        const Eigen::Vector4d c0 = centre(P[0]);
        const double cond = optri_intersect2(Pa[0], c0.data(), Pa[1], xa[0], xa[1], Xh);
        ck_assert_msg(cond > 0.3 * angle && cond < 3.0 * angle, "trial %d: sine %g, angle %g", t,
                      cond, angle);
        double u[2];
        optri_project(Pa[0], Xh, u);
        ck_assert_msg(std::hypot(u[0] - xa[0][0], u[1] - xa[0][1]) < 1e-12,
                      "trial %d (angle %g): %g off ray 0", t, angle,
                      std::hypot(u[0] - xa[0][0], u[1] - xa[0][1]));
    }
}
END_TEST

/* A point at a camera's centre, or seen by an affine camera, gets no depth
 * vote from it; the other cameras still vote. */
START_TEST(cheirality_leaves_out_affine_cameras_and_the_camera_at_whose_centre_the_point_is)
{
    double Pa[3][3][4];
    z_axis_cameras(Pa);
    const double sign[3] = {1.0, 1.0, 1.0};
    // At camera 1's centre: camera 0 says in front, camera 2 behind.
    double at1[4] = {0.0, 0.0, 1.0, 1.0};
    ck_assert_int_eq(optri_cheirality(3, Pa, sign, at1), OPTRI_BEHIND_CAMERA);
    ck_assert_int_eq(optri_cheirality(2, Pa, sign, at1), OPTRI_OK); // only camera 0 votes
    // Within 1e-13 of it: the same; 1e-6 from it: camera 1 votes again.
    double near1[4] = {1e-13, 0.0, 1.0, 1.0}, off1[4] = {0.0, 0.0, 1.0 - 1e-6, 1.0};
    ck_assert_int_eq(optri_cheirality(2, Pa, sign, near1), OPTRI_OK);
    ck_assert_int_eq(optri_cheirality(2, Pa, sign, off1), OPTRI_BEHIND_CAMERA);
    // An affine camera 1 (no depth sign) between the other two.
    double A[3][3][4];
    z_axis_cameras(A);
    for (int c = 0; c < 4; ++c)
        A[1][2][c] = c == 3 ? 1.0 : 0.0;
    const double asign[3] = {1.0, 0.0, 1.0};
    double X[4] = {0.1, 0.2, 5.0, 1.0}, between[4] = {0.1, 0.2, 1.5, 1.0};
    ck_assert_int_eq(optri_cheirality(3, A, asign, X), OPTRI_OK);
    ck_assert_int_eq(optri_cheirality(3, A, asign, between), OPTRI_BEHIND_CAMERA);
    const double only_affine[1] = {0.0};
    ck_assert_int_eq(optri_cheirality(1, A + 1, only_affine, X), OPTRI_OK);
}
END_TEST

START_TEST(projection_and_error_match_eigen)
{
    Rng rng(104);
    for (int t = 0; t < 200; ++t) {
        const Config c = random_config(rng, 3, Family::skewed);
        double P[3][3][4], x[3][2];
        arrays(c.P, c.x, P, x);
        const Eigen::Vector4d Xh(c.X_true.x(), c.X_true.y(), c.X_true.z(), 1.0);
        const double s = rng.uniform(-3, 3); // any scale and sign of Xh
        const double Xa[4] = {s * Xh(0), s * Xh(1), s * Xh(2), s * Xh(3)};
        double u[2];
        const double w = optri_project(P[0], Xa, u);
        const Eigen::Vector3d p = c.P[0] * (s * Xh);
        ck_assert(close(w, p(2), 1e-14));
        ck_assert(close(u[0], p(0) / p(2), 1e-13) && close(u[1], p(1) / p(2), 1e-13));
        ck_assert(close(optri_reprojection_error(3, P, x, Xa),
                        reprojection_error(c.P, c.x, c.X_true), 1e-9, 1e-20));
    }
}
END_TEST

START_TEST(polish_reaches_the_least_squares_point_and_never_makes_it_worse)
{
    Rng rng(105);
    int improved = 0;
    for (int t = 0; t < 300; ++t) {
        const int n = 2 + t % 3;
        const Config c = random_config(rng, n, Family::generic, 0.5, 5.0);
        double P[OPTRI_MAX_VIEWS][3][4], x[OPTRI_MAX_VIEWS][2], Xh[4];
        arrays(c.P, c.x, P, x);
        optri_dlt(n, P, x, 1, Xh);
        const double E0 = optri_reprojection_error(n, P, x, Xh);
        double E = E0;
        optri_refine_point(n, P, x, Xh, &E);
        ck_assert_msg(E <= E0, "trial %d: polish raised E from %.17g to %.17g", t, E0, E);
        ck_assert_msg(close(E, optri_reprojection_error(n, P, x, Xh), 1e-9, 1e-20),
                      "trial %d: E %.17g, reprojection error %.17g", t, E,
                      optri_reprojection_error(n, P, x, Xh));
        improved += E < E0;
        const OracleResult o = lm_oracle(c.P, c.x);
        ck_assert_msg(not_above(E, o.E, 1e-9, 1e-18), "trial %d: E %.17g above the oracle's %.17g",
                      t, E, o.E);
    }
    ck_assert_int_gt(improved, 250); // the DLT is rarely the optimum already
    // A point at infinity is left alone.
    const Config c = random_config(rng, 2, Family::generic);
    double P[2][3][4], x[2][2], Xh[4] = {1.0, 0.0, 0.0, 0.0}, E = 5.0;
    arrays(c.P, c.x, P, x);
    optri_refine_point(2, P, x, Xh, &E);
    ck_assert(Xh[0] == 1.0 && Xh[3] == 0.0 && E == 5.0);
}
END_TEST

START_TEST(cheirality_asks_that_every_depth_sign_agree)
{
    // Three cameras on the z axis looking along +z; depth = z - z_k.
    double Pa[3][3][4];
    z_axis_cameras(Pa);
    const double sign[3] = {1.0, 1.0, 1.0};
    auto at = [&](double z) {
        double Xh[4] = {0.1, 0.2, z, 1.0};
        return optri_cheirality(3, Pa, sign, Xh);
    };
    ck_assert_int_eq(at(5.0), OPTRI_OK);            // in front of all
    ck_assert_int_eq(at(-5.0), OPTRI_OK);           // behind all: consistent
    ck_assert_int_eq(at(1.5), OPTRI_BEHIND_CAMERA); // between the cameras
    ck_assert_int_eq(at(1.0), OPTRI_DEGENERATE);    // on camera 1's principal plane
    // -Xh is the same point; a camera with det M < 0 flips its sign.
    double Xneg[4] = {-0.1, -0.2, -5.0, -1.0};
    ck_assert_int_eq(optri_cheirality(3, Pa, sign, Xneg), OPTRI_OK);
    const double flipped[3] = {1.0, -1.0, 1.0};
    double Xh[4] = {0.1, 0.2, 5.0, 1.0};
    ck_assert_int_eq(optri_cheirality(3, Pa, flipped, Xh), OPTRI_BEHIND_CAMERA);
}
END_TEST

int main()
{
    Suite *s = suite_create("reconstruct");
    TCase *tc = make_tcase("reconstruct");
    tcase_add_test(tc, dlt_with_normalised_rows_is_the_svd_solution_and_without_is_opencvs);
    tcase_add_test(tc, dlt_of_one_ray_twice_is_degenerate);
    tcase_add_test(tc, two_consistent_rays_meet_where_the_closed_form_says);
    tcase_add_test(tc, intersection_stays_on_ray_0_however_narrow_the_angle);
    tcase_add_test(
        tc, cheirality_leaves_out_affine_cameras_and_the_camera_at_whose_centre_the_point_is);
    tcase_add_test(tc, projection_and_error_match_eigen);
    tcase_add_test(tc, polish_reaches_the_least_squares_point_and_never_makes_it_worse);
    tcase_add_test(tc, cheirality_asks_that_every_depth_sign_agree);
    suite_add_tcase(s, tc);
    return run_suite(s);
}
