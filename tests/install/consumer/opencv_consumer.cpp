/*
 * opencv_consumer.cpp -- the installation check's consumer of the OpenCV
 * component: find_package(optri COMPONENTS opencv) -> optri::opencv.
 *
 * The same noise-free scene as triangulate_exact_point.c, through the
 * drop-in: the two-view cv::triangulatePoints form (4xN homogeneous) and the
 * N-view cv::sfm form with three views (3xN).  Exit status 0 only if both
 * give the known point back to rounding.
 */
#include <cmath>
#include <cstdio>
#include <vector>

#include <opencv2/core.hpp>

#include "optri/opencv.hpp"

namespace
{

/* P = K [R | -R C] with a roll (c, s) about the optical axis, as in the C
 * consumer. */
cv::Matx34d make_camera(double c, double s, const cv::Vec3d &C)
{
    const cv::Matx33d K(800, 0, 320, 0, 800, 240, 0, 0, 1);
    const cv::Matx33d R(c, -s, 0, s, c, 0, 0, 0, 1);
    const cv::Vec3d t = -(R * C);
    const cv::Matx34d Rt(R(0, 0), R(0, 1), R(0, 2), t[0], R(1, 0), R(1, 1), R(1, 2), t[1], R(2, 0),
                         R(2, 1), R(2, 2), t[2]);
    return K * Rt;
}

cv::Point2d project(const cv::Matx34d &P, const cv::Vec3d &X)
{
    const cv::Vec3d h = P * cv::Vec4d(X[0], X[1], X[2], 1.0);
    return {h[0] / h[2], h[1] / h[2]};
}

/* 0 when X_est is X to rounding, else 1 (and a line saying why). */
int report(const char *what, const cv::Vec3d &X_est, const cv::Vec3d &X)
{
    const double err = cv::norm(X_est - X, cv::NORM_INF);
    const bool ok = err <= 1e-9; /* |X| ~ 5, exact data: rounding is ~1e-12 */
    std::printf("%s: X = (%.15g, %.15g, %.15g), |dX| = %.3g: %s\n", what, X_est[0], X_est[1],
                X_est[2], err, ok ? "ok" : "WRONG");
    return ok ? 0 : 1;
}

} // namespace

int main()
{
    const cv::Vec3d X(0.3, -0.2, 5.0);
    const std::vector<cv::Matx34d> P = {make_camera(1.0, 0.0, {0.0, 0.0, 0.0}),
                                        make_camera(0.8, 0.6, {1.0, 0.0, 0.0}),
                                        make_camera(0.8, -0.6, {0.0, 1.0, 0.5})};
    std::vector<std::vector<cv::Point2d>> x(3);
    for (int k = 0; k < 3; ++k)
        x[k].push_back(project(P[k], X));

    int failures = 0;
    try {
        cv::Mat X4;
        optri::triangulatePoints(P[0], P[1], x[0], x[1], X4);
        if (X4.rows != 4 || X4.cols != 1 || X4.type() != CV_64F) {
            std::printf("two views: output is %dx%d of type %d, want 4x1 CV_64F\n", X4.rows,
                        X4.cols, X4.type());
            return 1;
        }
        const double w = X4.at<double>(3);
        failures +=
            report("two views (cv::triangulatePoints form)",
                   cv::Vec3d(X4.at<double>(0) / w, X4.at<double>(1) / w, X4.at<double>(2) / w), X);

        cv::Mat X3;
        optri::triangulatePoints(x, P, X3);
        if (X3.rows != 3 || X3.cols != 1 || X3.type() != CV_64F) {
            std::printf("three views: output is %dx%d of type %d, want 3x1 CV_64F\n", X3.rows,
                        X3.cols, X3.type());
            return 1;
        }
        failures += report("three views (cv::sfm form)",
                           cv::Vec3d(X3.at<double>(0), X3.at<double>(1), X3.at<double>(2)), X);
    } catch (const cv::Exception &e) {
        std::printf("optri::triangulatePoints threw: %s\n", e.what());
        return 1;
    }
    return failures == 0 ? 0 : 1;
}
