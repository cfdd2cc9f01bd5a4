/*
 * matches_opencv_test.cpp -- on noise-free data optri::triangulatePoints
 * must return what cv::triangulatePoints returns, for every accepted input
 * form: the same Euclidean points, the same output shape and depth.  With
 * Method::Linear it must reproduce OpenCV's answer on noisy data too.
 *
 * Noise-free means: the points are the exact projections (in double) of
 * the 3-D points through the matrices exactly as passed, so a CV_32F matrix
 * is rounded first and the points are projected through the rounded one.
 * CV_32F points are then rounded once more; that rounding (about 3e-5 px)
 * is noise both methods see, and their CV_32F output holds 7 digits only
 * (the differences measured are 0.7e-7 .. 1.4e-7), so those layouts are
 * compared to 1e-6 relative instead of 1e-9.  CV_64F points agree to 1e-13.
 */
#include <string>
#include <vector>

#include <optri/opencv.hpp>

#include "opencv_test_util.hpp"
#include "random.h"
#include "scenes.h"

#include "check_util.h"

using namespace optri_test;

namespace
{

/* A random two-view rig from tests/support and n points in the unit cube
 * it looks at. */
struct TwoViews {
    cv::Mat_<double> P[2];
    std::vector<Eigen::Vector3d> X;
};

TwoViews random_two_views(Rng &rng, int n)
{
    const Config c = random_config(rng, 2, Family::generic);
    TwoViews t;
    for (int k = 0; k < 2; k++) {
        t.P[k] = to_mat(c.P[k]);
    }
    for (int i = 0; i < n; i++) {
        t.X.push_back(rng.in_cube(1.0));
    }
    return t;
}

/* Exact projections of X through P (double arithmetic). */
cv::Mat_<double> project(const cv::Mat_<double> &P, const std::vector<Eigen::Vector3d> &X)
{
    const Mat34 Pe = to_eigen(P);
    std::vector<Eigen::Vector2d> x;
    for (const Eigen::Vector3d &p : X) {
        x.push_back(optri_test::project(Pe, p));
    }
    return to_mat(x);
}

} // namespace

START_TEST(noise_free_points_equal_cv_triangulate_points_for_every_input_form)
{
    Rng rng(20240601);
    int compared = 0;
    for (int rig = 0; rig < 10; rig++) {
        const TwoViews t = random_two_views(rng, 25);
        for (int mdepth : {CV_64F, CV_32F}) {
            cv::Mat P[2];
            cv::Mat_<double> Pused[2];
            for (int k = 0; k < 2; k++) {
                t.P[k].convertTo(P[k], mdepth);
                P[k].convertTo(Pused[k], CV_64F);
            }
            const std::vector<PointArg> a = point_layouts(project(Pused[0], t.X));
            const std::vector<PointArg> b = point_layouts(project(Pused[1], t.X));
            for (size_t l = 0; l < a.size(); l++) {
                cv::Mat ours, ref;
                cv::triangulatePoints(P[0], P[1], a[l].arg(), b[l].arg(), ref);
                optri::triangulatePoints(P[0], P[1], a[l].arg(), b[l].arg(), ours);
                ck_assert_msg(ours.size() == ref.size() && ours.type() == ref.type(),
                              "%s: optri gives %dx%d %s, OpenCV %dx%d %s", a[l].name.c_str(),
                              ours.rows, ours.cols, cv::typeToString(ours.type()).c_str(), ref.rows,
                              ref.cols, cv::typeToString(ref.type()).c_str());
                const double tol = a[l].depth == CV_64F ? 1e-9 : 1e-6;
                const double rel = max_relative_difference(euclidean(ours), euclidean(ref));
                ck_assert_msg(rel <= tol, "rig %d, %s matrices, %s points: relative difference %g",
                              rig, mdepth == CV_64F ? "CV_64F" : "CV_32F", a[l].name.c_str(), rel);
                compared++;
            }
        }
    }
    ck_assert_int_eq(compared, 10 * 2 * 8);
}
END_TEST

START_TEST(mixed_inputs_give_the_output_depth_opencv_gives)
{
    Rng rng(77);
    const TwoViews t = random_two_views(rng, 12);
    const std::vector<PointArg> a = point_layouts(project(t.P[0], t.X));
    const std::vector<PointArg> b = point_layouts(project(t.P[1], t.X));
    cv::Mat P1f;
    t.P[0].convertTo(P1f, CV_32F);
    const cv::Matx34d P2x(t.P[1]);
    // Every pair of different point forms, with a CV_32F and a Matx34d matrix.
    for (size_t i = 0; i < a.size(); i++) {
        for (size_t j = 0; j < b.size(); j++) {
            if (i == j) {
                continue;
            }
            cv::Mat ours, ref;
            cv::triangulatePoints(t.P[0], t.P[1], a[i].arg(), b[j].arg(), ref);
            optri::triangulatePoints(P1f, P2x, a[i].arg(), b[j].arg(), ours);
            ck_assert_msg(ours.size() == ref.size() && ours.type() == ref.type(),
                          "%s + %s: optri %s, OpenCV %s", a[i].name.c_str(), b[j].name.c_str(),
                          cv::typeToString(ours.type()).c_str(),
                          cv::typeToString(ref.type()).c_str());
        }
    }
}
END_TEST

START_TEST(linear_method_reproduces_cv_triangulate_points_on_noisy_data)
{
    Rng rng(4334);
    optri::TriangulationOptions opt;
    opt.method = optri::Method::Linear;
    for (int rig = 0; rig < 20; rig++) {
        const TwoViews t = random_two_views(rng, 30);
        cv::Mat_<double> x[2];
        for (int k = 0; k < 2; k++) {
            x[k] = project(t.P[k], t.X);
            for (double &v : x[k]) {
                v += 2.0 * rng.normal();
            }
        }
        cv::Mat ours, ref, err, st, it;
        cv::triangulatePoints(t.P[0], t.P[1], x[0], x[1], ref);
        optri::triangulatePoints(t.P[0], t.P[1], x[0], x[1], ours, opt, err, st, it);
        const double rel = max_relative_difference(euclidean(ours), euclidean(ref));
        ck_assert_msg(rel <= 1e-9, "rig %d: linear differs from OpenCV by %g relative", rig, rel);
        for (int i = 0; i < ours.cols; i++) {
            ck_assert_int_eq(it.at<int>(i), 0);
        }
    }
}
END_TEST

START_TEST(output_replaces_whatever_points4d_held_like_opencv)
{
    Rng rng(5);
    const TwoViews t = random_two_views(rng, 7);
    const cv::Mat_<double> a = project(t.P[0], t.X), b = project(t.P[1], t.X);
    // A preallocated output of the wrong size and type is reallocated, as
    // cv::triangulatePoints does.
    cv::Mat ours(10, 3, CV_8UC3, cv::Scalar::all(7)), ref = ours.clone();
    cv::triangulatePoints(t.P[0], t.P[1], a, b, ref);
    optri::triangulatePoints(t.P[0], t.P[1], a, b, ours);
    ck_assert(ours.size() == ref.size() && ours.type() == ref.type());
    ck_assert(max_relative_difference(euclidean(ours), euclidean(ref)) <= 1e-9);
    // A non-continuous view (a column range of a wider matrix) reads correctly.
    cv::Mat_<double> wide_a(2, 20, 0.0), wide_b(2, 20, 0.0);
    a.copyTo(wide_a.colRange(5, 12));
    b.copyTo(wide_b.colRange(5, 12));
    cv::Mat roi;
    optri::triangulatePoints(t.P[0], t.P[1], wide_a.colRange(5, 12), wide_b.colRange(5, 12), roi);
    ck_assert(max_relative_difference(euclidean(roi), euclidean(ref)) <= 1e-9);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("opencv.matches_opencv");
    TCase *tc = make_tcase("matches_opencv");
    tcase_add_test(tc, noise_free_points_equal_cv_triangulate_points_for_every_input_form);
    tcase_add_test(tc, mixed_inputs_give_the_output_depth_opencv_gives);
    tcase_add_test(tc, linear_method_reproduces_cv_triangulate_points_on_noisy_data);
    tcase_add_test(tc, output_replaces_whatever_points4d_held_like_opencv);
    suite_add_tcase(s, tc);
    return run_suite(s);
}
