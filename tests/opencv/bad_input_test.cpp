/*
 * bad_input_test.cpp -- where cv::triangulatePoints silently returns garbage
 * (or crashes), optri throws cv::Exception whose code and message name the
 * problem; and empty input gives empty output.
 */
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <typeinfo>
#include <vector>

#include <optri/opencv.hpp>

#include "opencv_test_util.hpp"

#include "check_util.h"

using namespace optri_test;

namespace
{

const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

/* Runs f; it must throw cv::Exception with the given code and a message
 * holding every one of words. */
void expect_error(const char *what, int code, const std::vector<std::string> &words,
                  const std::function<void()> &f)
{
    bool thrown = false;
    try {
        f();
    } catch (const cv::Exception &e) {
        thrown = true;
        ck_assert_msg(e.code == code, "%s: code %d, expected %d; message: %s", what, e.code, code,
                      e.err.c_str());
        for (const std::string &w : words) {
            ck_assert_msg(e.err.find(w) != std::string::npos, "%s: message \"%s\" lacks \"%s\"",
                          what, e.err.c_str(), w.c_str());
        }
    } catch (const std::exception &e) {
        ck_abort_msg("%s: threw a %s (%s), not cv::Exception", what, typeid(e).name(), e.what());
    }
    ck_assert_msg(thrown, "%s: nothing was thrown", what);
}

/* A valid pair of cameras and five points seen by both. */
struct Valid {
    cv::Mat P1, P2;
    cv::Mat x1, x2; // 2 x 5 CV_64F
};

Valid valid()
{
    Valid v;
    v.P1 = (cv::Mat_<double>(3, 4) << 800, 0, 320, 0, 0, 800, 240, 0, 0, 0, 1, 0);
    v.P2 = (cv::Mat_<double>(3, 4) << 800, 0, 320, -400, 0, 800, 240, 0, 0, 0, 1, 0);
    v.x1 = (cv::Mat_<double>(2, 5) << 100, 200, 300, 400, 500, 50, 100, 150, 200, 250);
    v.x2 = (cv::Mat_<double>(2, 5) << 60, 160, 260, 360, 460, 50, 100, 150, 200, 250);
    return v;
}

void tri(const cv::Mat &P1, const cv::Mat &P2, const cv::Mat &x1, const cv::Mat &x2)
{
    cv::Mat out;
    optri::triangulatePoints(P1, P2, x1, x2, out);
}

} // namespace

START_TEST(integer_and_half_float_points_are_refused)
{
    const Valid v = valid();
    for (int depth : {CV_8U, CV_16U, CV_16S, CV_32S}) {
        cv::Mat xi;
        v.x1.convertTo(xi, depth);
        expect_error("integer points", cv::Error::StsUnsupportedFormat,
                     {"projPoints1", cv::depthToString(depth), "CV_32F or CV_64F"},
                     [&] { tri(v.P1, v.P2, xi, v.x2); });
    }
    cv::Mat xh;
    v.x2.convertTo(xh, CV_16F);
    expect_error("half-float points", cv::Error::StsUnsupportedFormat,
                 {"projPoints2", "half-float"}, [&] { tri(v.P1, v.P2, v.x1, xh); });
    const std::vector<cv::Point2i> vi(5, cv::Point2i(1, 2));
    expect_error("std::vector<Point2i>", cv::Error::StsUnsupportedFormat, {"CV_32S"}, [&] {
        cv::Mat out;
        optri::triangulatePoints(v.P1, v.P2, vi, v.x2, out);
    });
}
END_TEST

START_TEST(point_matrices_of_the_wrong_shape_are_refused)
{
    const Valid v = valid();
    expect_error("Nx2 points", cv::Error::StsBadSize, {"projPoints1", "5x2", "Nx2", "2xN"},
                 [&] { tri(v.P1, v.P2, v.x1.t(), v.x2); });
    cv::Mat h1;
    cv::vconcat(v.x1, cv::Mat::ones(1, 5, CV_64F), h1);
    expect_error("3xN homogeneous points", cv::Error::StsBadSize,
                 {"projPoints1", "3x5", "homogeneous", "convertPointsFromHomogeneous"},
                 [&] { tri(v.P1, v.P2, h1, v.x2); });
    const cv::Mat c3(1, 5, CV_64FC3, cv::Scalar(1, 2, 1));
    expect_error("three-channel points", cv::Error::StsBadSize, {"projPoints2", "homogeneous"},
                 [&] { tri(v.P1, v.P2, v.x1, c3); });
    const cv::Mat c2(2, 3, CV_64FC2, cv::Scalar(1, 2));
    expect_error("2x3 two-channel points", cv::Error::StsBadSize, {"projPoints2", "1xN or Nx1"},
                 [&] { tri(v.P1, v.P2, v.x1, c2); });
    const cv::Mat r5(5, 5, CV_64F, cv::Scalar(1));
    expect_error("5x5 points", cv::Error::StsBadSize, {"projPoints1", "5x5", "2xN"},
                 [&] { tri(v.P1, v.P2, r5, v.x2); });
    const int sizes[3] = {2, 5, 2};
    const cv::Mat cube(3, sizes, CV_64F, cv::Scalar(0));
    expect_error("3-D array of points", cv::Error::StsBadSize, {"projPoints1", "3-dimensional"},
                 [&] { tri(v.P1, v.P2, cube, v.x2); });
}
END_TEST

START_TEST(different_point_counts_are_refused)
{
    const Valid v = valid();
    expect_error("5 and 4 points", cv::Error::StsUnmatchedSizes,
                 {"projPoints1 has 5 points", "projPoints2 has 4"},
                 [&] { tri(v.P1, v.P2, v.x1, v.x2.colRange(0, 4)); });
    expect_error("points and no points", cv::Error::StsUnmatchedSizes, {"has 0"},
                 [&] { tri(v.P1, v.P2, v.x1, cv::Mat()); });
}
END_TEST

START_TEST(matrices_that_are_not_3x4_are_refused)
{
    const Valid v = valid();
    expect_error("3x3 matrix", cv::Error::StsBadSize, {"projMatr1", "3x3", "3x4"},
                 [&] { tri(v.P1.colRange(0, 3), v.P2, v.x1, v.x2); });
    expect_error("4x3 (transposed) matrix", cv::Error::StsBadSize, {"projMatr2", "4x3", "3x4"},
                 [&] { tri(v.P1, v.P2.t(), v.x1, v.x2); });
    expect_error("1x12 matrix", cv::Error::StsBadSize, {"projMatr1", "1x12"},
                 [&] { tri(v.P1.reshape(1, 1), v.P2, v.x1, v.x2); });
    expect_error("two-channel 3x2 matrix", cv::Error::StsBadSize, {"projMatr2", "3x2"},
                 [&] { tri(v.P1, v.P2.reshape(2, 3), v.x1, v.x2); });
    expect_error("empty matrix", cv::Error::StsBadSize, {"projMatr1", "empty"},
                 [&] { tri(cv::Mat(), v.P2, v.x1, v.x2); });
    cv::Mat Pi;
    v.P1.convertTo(Pi, CV_32S);
    expect_error("integer matrix", cv::Error::StsUnsupportedFormat,
                 {"projMatr1", "CV_32S", "CV_32F or CV_64F"}, [&] { tri(Pi, v.P2, v.x1, v.x2); });
}
END_TEST

START_TEST(non_finite_values_are_refused_naming_the_point)
{
    const Valid v = valid();
    for (double bad : {kNaN, kInf, -kInf}) {
        cv::Mat x = v.x2.clone();
        x.at<double>(1, 3) = bad;
        expect_error("non-finite point", cv::Error::StsBadArg, {"projPoints2", "point 3", "finite"},
                     [&] { tri(v.P1, v.P2, v.x1, x); });
        cv::Mat xf;
        x.convertTo(xf, CV_32F);
        expect_error("non-finite CV_32F point", cv::Error::StsBadArg, {"projPoints2", "point 3"},
                     [&] { tri(v.P1, v.P2, v.x1, xf); });
        cv::Mat P = v.P2.clone();
        P.at<double>(2, 1) = bad;
        expect_error("non-finite matrix", cv::Error::StsBadArg, {"projMatr2", "NaN or Inf"},
                     [&] { tri(v.P1, P, v.x1, v.x2); });
    }
}
END_TEST

START_TEST(matrices_that_are_not_cameras_are_refused)
{
    const Valid v = valid();
    expect_error("zero matrix", cv::Error::StsBadArg, {"projMatr1", "rank"},
                 [&] { tri(cv::Mat::zeros(3, 4, CV_64F), v.P2, v.x1, v.x2); });
    cv::Mat P = v.P2.clone();
    v.P2.row(0).copyTo(P.row(1)); // two equal rows: rank 2
    expect_error("rank-2 matrix", cv::Error::StsBadArg, {"projMatr2", "rank"},
                 [&] { tri(v.P1, P, v.x1, v.x2); });
    // Same centre: P2 = H P1 for an invertible H.
    const cv::Mat H = (cv::Mat_<double>(3, 3) << 1, 0.1, 5, -0.2, 1, 3, 0.001, 0, 1);
    const cv::Mat Psame = H * v.P1;
    expect_error("coincident centres", cv::Error::StsBadArg, {"centres coincide"},
                 [&] { tri(v.P1, Psame, v.x1, v.x2); });
}
END_TEST

START_TEST(bad_options_are_refused_naming_the_field_with_the_cores_rule)
{
    const Valid v = valid();
    struct Case {
        const char *what;
        void (*edit)(optri::TriangulationOptions &);
        const char *field;
        optri_option_t core_field;
    } cases[] = {
        {"maxIterations 0", [](optri::TriangulationOptions &o) { o.maxIterations = 0; },
         "options.maxIterations", OPTRI_OPTION_MAX_ITERATIONS},
        {"maxIterations above the limit",
         [](optri::TriangulationOptions &o) { o.maxIterations = OPTRI_MAX_ITERATIONS + 1; },
         "options.maxIterations", OPTRI_OPTION_MAX_ITERATIONS},
        {"negative tol", [](optri::TriangulationOptions &o) { o.tol = -1e-12; }, "options.tol",
         OPTRI_OPTION_TOL},
        {"NaN tol", [](optri::TriangulationOptions &o) { o.tol = kNaN; }, "options.tol",
         OPTRI_OPTION_TOL},
        {"negative thread count", [](optri::TriangulationOptions &o) { o.threads = -1; },
         "options.threads", OPTRI_OPTION_N_THREADS},
        {"thread count above the limit",
         [](optri::TriangulationOptions &o) { o.threads = OPTRI_MAX_THREADS + 1; },
         "options.threads", OPTRI_OPTION_N_THREADS},
        {"solver out of the enum",
         [](optri::TriangulationOptions &o) { o.solver = static_cast<optri::Solver>(2); }, nullptr,
         OPTRI_OPTION_NONE}, // Fast: valid, the control case
        {"negative f0", [](optri::TriangulationOptions &o) { o.f0 = -1.0; }, "options.f0",
         OPTRI_OPTION_F0},
        {"infinite f0", [](optri::TriangulationOptions &o) { o.f0 = kInf; }, "options.f0",
         OPTRI_OPTION_F0},
    };
    for (const Case &c : cases) {
        optri::TriangulationOptions o;
        c.edit(o);
        auto call = [&] {
            cv::Mat out;
            optri::triangulatePoints(v.P1, v.P2, v.x1, v.x2, out, o);
            std::vector<cv::Mat> x = {v.x1, v.x2}, P = {v.P1, v.P2};
            optri::triangulatePoints(x, P, out, o);
        };
        if (c.field == nullptr) {
            call();
            continue;
        }
        expect_error(c.what, cv::Error::StsOutOfRange,
                     {"optri::triangulatePoints", c.field, optri_option_rule(c.core_field)}, call);
    }
}
END_TEST

START_TEST(a_rig_the_method_cannot_use_is_refused_and_linear_needs_two_distinct_centres)
{
    // Views 0 and 1 share a centre; view 2 does not.
    const Valid v = valid();
    const cv::Mat H = (cv::Mat_<double>(3, 3) << 1, 0.1, 5, -0.2, 1, 3, 0.001, 0, 1);
    const cv::Mat P3 = (cv::Mat_<double>(3, 4) << 800, 0, 320, 0, 0, 800, 240, -300, 0, 0, 1, 0);
    const std::vector<cv::Mat> P = {v.P1, H * v.P1, P3};
    // Noise-free points at depth 4: X = (u - 320, v - 240, 800) * 4 / 800.
    std::vector<cv::Mat> x(3, cv::Mat(2, 5, CV_64F));
    cv::Mat_<double> X(3, 5);
    for (int i = 0; i < 5; i++) {
        const double d = 4.0 / 800.0;
        X(0, i) = (v.x1.at<double>(0, i) - 320) * d;
        X(1, i) = (v.x1.at<double>(1, i) - 240) * d;
        X(2, i) = 4.0;
    }
    for (int k = 0; k < 3; k++) {
        cv::Mat_<double> xk(2, 5);
        for (int i = 0; i < 5; i++) {
            const cv::Mat_<double> h =
                P[k] * (cv::Mat_<double>(4, 1) << X(0, i), X(1, i), X(2, i), 1.0);
            xk(0, i) = h(0) / h(2);
            xk(1, i) = h(1) / h(2);
        }
        x[k] = xk;
    }
    cv::Mat out;
    expect_error("optimal, two of three centres coincide", cv::Error::StsBadArg,
                 {"centres coincide", "Method::Linear"},
                 [&] { optri::triangulatePoints(x, P, out); });
    optri::TriangulationOptions lin;
    lin.method = optri::Method::Linear;
    cv::Mat st;
    optri::triangulatePoints(x, P, out, lin, cv::noArray(), st);
    ck_assert_msg(cv::norm(out, X, cv::NORM_INF) < 1e-9, "linear: off by %g",
                  cv::norm(out, X, cv::NORM_INF));
    ck_assert_int_eq(cv::countNonZero(st), 0);
    const std::vector<cv::Mat> Pone = {v.P1, H * v.P1, 2.0 * v.P1};
    expect_error("linear, every centre the same", cv::Error::StsBadArg, {"all camera centres"},
                 [&] { optri::triangulatePoints(x, Pone, out, lin); });
    // Four views of one centre: the optimal method's verdict names the same
    // cause (from four views on it too needs only two distinct centres).
    const std::vector<cv::Mat> P4 = {v.P1, H * v.P1, 2.0 * v.P1, -1.0 * v.P1};
    const std::vector<cv::Mat> x4 = {x[0], x[0], x[0], x[0]};
    expect_error("optimal, four views of one centre", cv::Error::StsBadArg, {"all camera centres"},
                 [&] { optri::triangulatePoints(x4, P4, out); });
}
END_TEST

START_TEST(bad_view_lists_are_refused)
{
    const Valid v = valid();
    const std::vector<cv::Mat> x2 = {v.x1, v.x2}, P2 = {v.P1, v.P2};
    cv::Mat out;
    expect_error("one view", cv::Error::StsBadSize, {"at least 2"}, [&] {
        optri::triangulatePoints(std::vector<cv::Mat>{v.x1}, std::vector<cv::Mat>{v.P1}, out);
    });
    expect_error("views and matrices differ", cv::Error::StsUnmatchedSizes,
                 {"2 views", "3 matrices"}, [&] {
                     optri::triangulatePoints(x2, std::vector<cv::Mat>{v.P1, v.P2, v.P1}, out);
                 });
    const std::vector<cv::Mat> x9(OPTRI_MAX_VIEWS + 1, v.x1), P9(OPTRI_MAX_VIEWS + 1, v.P1);
    expect_error("too many views", cv::Error::StsOutOfRange, {"at most"},
                 [&] { optri::triangulatePoints(x9, P9, out); });
    expect_error("points as one Mat", cv::Error::StsBadArg, {"points2d", "list"},
                 [&] { optri::triangulatePoints(v.x1, P2, out); });
    expect_error(
        "different counts per view", cv::Error::StsUnmatchedSizes,
        {"points2d[0] has 5", "points2d[1] has 3"}, [&] {
            optri::triangulatePoints(std::vector<cv::Mat>{v.x1, v.x2.colRange(0, 3)}, P2, out);
        });
    expect_error("Nx2 points in a view", cv::Error::StsBadSize, {"points2d[1]", "Nx2"}, [&] {
        optri::triangulatePoints(std::vector<cv::Mat>{v.x1, cv::Mat(v.x2.t())}, P2, out);
    });
    expect_error(
        "3x3 matrix in the list", cv::Error::StsBadSize, {"projection_matrices[1]", "3x3"}, [&] {
            optri::triangulatePoints(x2, std::vector<cv::Mat>{v.P1, v.P2.colRange(0, 3)}, out);
        });
}
END_TEST

START_TEST(correct_matches_refuses_bad_input)
{
    const Valid v = valid();
    const cv::Mat F = (cv::Mat_<double>(3, 3) << 0, 0, 0, 0, 0, -1, 0, 1, 0);
    const cv::Mat p1 = cv::Mat(v.x1.t()).reshape(2, 1), p2 = cv::Mat(v.x2.t()).reshape(2, 1);
    cv::Mat n1, n2;
    expect_error("3x4 F", cv::Error::StsBadSize, {"optri::correctMatches", "F is 3x4"},
                 [&] { optri::correctMatches(v.P1, p1, p2, n1, n2); });
    cv::Mat Fi;
    F.convertTo(Fi, CV_32S);
    expect_error("integer F", cv::Error::StsUnsupportedFormat, {"F has depth CV_32S"},
                 [&] { optri::correctMatches(Fi, p1, p2, n1, n2); });
    cv::Mat Fn = F.clone();
    Fn.at<double>(0, 0) = kNaN;
    expect_error("NaN F", cv::Error::StsBadArg, {"F holds NaN"},
                 [&] { optri::correctMatches(Fn, p1, p2, n1, n2); });
    expect_error("zero F", cv::Error::StsBadArg, {"F is zero or of rank < 2"},
                 [&] { optri::correctMatches(cv::Mat::zeros(3, 3, CV_64F), p1, p2, n1, n2); });
    const cv::Mat F1 = (cv::Mat_<double>(3, 3) << 1, 2, 3, 2, 4, 6, 3, 6, 9);
    expect_error("rank-1 F", cv::Error::StsBadArg, {"F is zero or of rank < 2"},
                 [&] { optri::correctMatches(F1, p1, p2, n1, n2); });
    expect_error("Nx2 points", cv::Error::StsBadSize, {"points1", "Nx2"},
                 [&] { optri::correctMatches(F, cv::Mat(v.x1.t()), p2, n1, n2); });
    cv::Mat pi;
    p2.convertTo(pi, CV_32SC2);
    expect_error("integer points", cv::Error::StsUnsupportedFormat, {"points2", "CV_32S"},
                 [&] { optri::correctMatches(F, p1, pi, n1, n2); });
    expect_error("different counts", cv::Error::StsUnmatchedSizes,
                 {"points1 has 5 points", "points2 has 4"},
                 [&] { optri::correctMatches(F, p1, p2.colRange(0, 4), n1, n2); });
    cv::Mat pn = p1.clone();
    pn.at<cv::Vec2d>(2)[0] = kNaN;
    expect_error("NaN point", cv::Error::StsBadArg, {"points1", "point 2"},
                 [&] { optri::correctMatches(F, pn, p2, n1, n2); });
}
END_TEST

START_TEST(undetermined_points_are_reported_not_thrown)
{
    // Rectified cameras and zero disparity: the two rays are parallel.
    const Valid v = valid();
    cv::Mat x2 = v.x2.clone();
    v.x1.col(2).copyTo(x2.col(2));
    cv::Mat out, err, st, it;
    optri::triangulatePoints(v.P1, v.P2, v.x1, x2, out, optri::TriangulationOptions(), err, st, it);
    ck_assert_int_eq(out.cols, 5);
    for (int i = 0; i < 5; i++) {
        const int want = i == 2 ? OPTRI_DEGENERATE : OPTRI_OK;
        ck_assert_msg(st.at<int>(i) == want, "point %d: status %s", i,
                      optri::statusName(st.at<int>(i)).c_str());
    }
    const std::string name = optri::statusName(OPTRI_DEGENERATE);
    ck_assert_str_eq(name.c_str(), "degenerate");
    // The plain call does not throw for it either, and writes it as the
    // point at infinity it is: unit norm, w = 0 exactly, and the direction
    // of the rays, in front of the cameras.  Both cameras are K [I | t]
    // here, so that direction is K^-1 (u, v, 1), normalised.
    optri::triangulatePoints(v.P1, v.P2, v.x1, x2, out);
    ck_assert_int_eq(out.cols, 5);
    const cv::Mat h = out.col(2);
    const cv::Mat K = v.P1.colRange(0, 3);
    cv::Mat d =
        K.inv() * (cv::Mat_<double>(3, 1) << v.x1.at<double>(0, 2), v.x1.at<double>(1, 2), 1.0);
    d /= cv::norm(d);
    ck_assert_msg(cv::checkRange(h) && h.at<double>(3) == 0.0 &&
                      std::fabs(cv::norm(h) - 1.0) <= 1e-12 &&
                      cv::norm(h.rowRange(0, 3), d, cv::NORM_INF) <= 1e-12,
                  "parallel rays give (%g, %g, %g, %g), expected (%g, %g, %g, 0)", h.at<double>(0),
                  h.at<double>(1), h.at<double>(2), h.at<double>(3), d.at<double>(0),
                  d.at<double>(1), d.at<double>(2));
    // Every other column keeps the convention too: unit norm, w >= 0.
    for (int i = 0; i < 5; i++)
        ck_assert(std::fabs(cv::norm(out.col(i)) - 1.0) <= 1e-12 && out.at<double>(3, i) >= 0.0);
}
END_TEST

START_TEST(empty_input_gives_empty_output)
{
    const Valid v = valid();
    cv::Mat out(3, 3, CV_8U), err, st, it;
    optri::triangulatePoints(v.P1, v.P2, cv::Mat(), cv::Mat(), out);
    ck_assert(out.empty() && out.rows == 4 && out.cols == 0 && out.type() == CV_64F);
    const std::vector<cv::Point2f> none;
    optri::triangulatePoints(v.P1, v.P2, none, none, out, optri::TriangulationOptions(), err, st,
                             it);
    ck_assert(out.empty() && out.rows == 4 && out.type() == CV_32F);
    ck_assert(err.empty() && st.empty() && it.empty());
    optri::triangulatePoints(v.P1, v.P2, cv::Mat(2, 0, CV_64F), cv::Mat(2, 0, CV_64F), out);
    ck_assert(out.empty() && out.rows == 4 && out.type() == CV_64F);

    cv::Mat X;
    optri::triangulatePoints(std::vector<std::vector<cv::Point2d>>(3),
                             std::vector<cv::Mat>{v.P1, v.P2, v.P1 + v.P2}, X);
    ck_assert(X.empty() && X.rows == 3 && X.type() == CV_64F);

    const cv::Mat F = (cv::Mat_<double>(3, 3) << 0, 0, 0, 0, 0, -1, 0, 1, 0);
    std::vector<cv::Point2f> n1(4), n2(4);
    optri::correctMatches(F, none, none, n1, n2);
    ck_assert(n1.empty() && n2.empty());
    cv::Mat m1, m2;
    optri::correctMatches(F, cv::Mat(1, 0, CV_64FC2), cv::Mat(1, 0, CV_64FC2), m1, m2);
    ck_assert(m1.empty() && m2.empty());
    // Empty input is still checked: a bad matrix throws with no points.
    expect_error("no points, bad matrix", cv::Error::StsBadSize, {"projMatr1"},
                 [&] { tri(cv::Mat::eye(3, 3, CV_64F), v.P2, cv::Mat(), cv::Mat()); });
}
END_TEST

START_TEST(lone_nan_inf_and_single_views_are_refused_naming_the_point)
{
    // Issue 21, point 3: in the N-view form a (NaN, NaN) pair is a view the
    // point lacks (partial_tracks_test); anything else non-finite is refused,
    // and so is a point left with fewer than two views.
    const Valid v = valid();
    const std::vector<cv::Mat> P = {v.P1, v.P2, v.P1 + v.P2};
    const std::vector<cv::Mat> x = {v.x1, v.x2, v.x2};
    cv::Mat X;
    auto with = [&](int k, int i, double u, double w) {
        std::vector<cv::Mat> y;
        for (const cv::Mat &m : x)
            y.push_back(m.clone());
        y[k].at<double>(0, i) = u;
        y[k].at<double>(1, i) = w;
        return y;
    };
    const std::vector<cv::Mat> lone = with(1, 2, 5.0, kNaN);
    expect_error("lone NaN", cv::Error::StsBadArg, {"points2d[1]", "point 2", "both NaN"},
                 [&] { optri::triangulatePoints(lone, P, X); });
    const std::vector<cv::Mat> inf = with(2, 1, kInf, kNaN);
    expect_error("Inf", cv::Error::StsBadArg, {"points2d[2]", "point 1"},
                 [&] { optri::triangulatePoints(inf, P, X); });
    std::vector<cv::Mat> one = with(1, 0, kNaN, kNaN);
    one[2].at<double>(0, 0) = one[2].at<double>(1, 0) = kNaN;
    expect_error("one view", cv::Error::StsBadSize, {"point 0", "fewer than two views"},
                 [&] { optri::triangulatePoints(one, P, X); });
    // The two-view form keeps cv::triangulatePoints' contract: no missing views.
    const cv::Mat x2 = with(1, 2, kNaN, kNaN)[1];
    expect_error("two-view form", cv::Error::StsBadArg, {"projPoints2", "point 2", "finite"},
                 [&] { optri::triangulatePoints(v.P1, v.P2, v.x1, x2, X); });
}
END_TEST

int main(void)
{
    Suite *s = suite_create("opencv.bad_input");
    TCase *tc = make_tcase("bad_input");
    tcase_add_test(tc, integer_and_half_float_points_are_refused);
    tcase_add_test(tc, point_matrices_of_the_wrong_shape_are_refused);
    tcase_add_test(tc, different_point_counts_are_refused);
    tcase_add_test(tc, matrices_that_are_not_3x4_are_refused);
    tcase_add_test(tc, non_finite_values_are_refused_naming_the_point);
    tcase_add_test(tc, matrices_that_are_not_cameras_are_refused);
    tcase_add_test(tc, bad_options_are_refused_naming_the_field_with_the_cores_rule);
    tcase_add_test(tc,
                   a_rig_the_method_cannot_use_is_refused_and_linear_needs_two_distinct_centres);
    tcase_add_test(tc, bad_view_lists_are_refused);
    tcase_add_test(tc, correct_matches_refuses_bad_input);
    tcase_add_test(tc, undetermined_points_are_reported_not_thrown);
    tcase_add_test(tc, empty_input_gives_empty_output);
    tcase_add_test(tc, lone_nan_inf_and_single_views_are_refused_naming_the_point);
    suite_add_tcase(s, tc);
    return run_suite(s);
}
