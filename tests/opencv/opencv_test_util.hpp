/*
 * opencv_test_util.hpp -- shared pieces of the optri::opencv tests: the
 * point layouts OpenCV users pass, conversions between Eigen scenes and
 * cv::Mat, and reprojection errors computed here, independently of optri.
 */
#ifndef OPTRI_TEST_OPENCV_UTIL_HPP
#define OPTRI_TEST_OPENCV_UTIL_HPP

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>

#include "camera.h"

namespace optri_test
{

/* One way of passing N points to cv::triangulatePoints. */
struct PointArg {
    std::string name;
    cv::Mat mat;                 // used unless a vector is
    std::vector<cv::Point2f> vf; // used when is_vf
    std::vector<cv::Point2d> vd; // used when is_vd
    bool is_vf = false;
    bool is_vd = false;
    int depth = CV_64F;

    cv::_InputArray arg() const
    {
        if (is_vf) {
            return cv::_InputArray(vf);
        }
        if (is_vd) {
            return cv::_InputArray(vd);
        }
        return cv::_InputArray(mat);
    }
};

/* Every accepted layout and depth of the 2xN points xy: 2xN single-channel,
 * 1xN and Nx1 two-channel, each CV_32F and CV_64F, and std::vector<Point2f>
 * and std::vector<Point2d>. */
inline std::vector<PointArg> point_layouts(const cv::Mat_<double> &xy)
{
    std::vector<PointArg> out;
    const int n = xy.cols;
    for (int depth : {CV_64F, CV_32F}) {
        const std::string d = depth == CV_64F ? "64F" : "32F";
        PointArg rows;
        rows.name = "2xN CV_" + d;
        xy.convertTo(rows.mat, depth);
        rows.depth = depth;
        out.push_back(rows);

        cv::Mat pairs = cv::Mat(xy.t()).reshape(2, n); // Nx1 two-channel, double
        PointArg col;
        col.name = "Nx1 CV_" + d + "C2";
        pairs.convertTo(col.mat, CV_MAKETYPE(depth, 2));
        col.depth = depth;
        out.push_back(col);

        PointArg row;
        row.name = "1xN CV_" + d + "C2";
        row.mat = col.mat.reshape(2, 1).clone();
        row.depth = depth;
        out.push_back(row);
    }
    PointArg vd;
    vd.name = "std::vector<Point2d>";
    vd.is_vd = true;
    PointArg vf;
    vf.name = "std::vector<Point2f>";
    vf.is_vf = true;
    vf.depth = CV_32F;
    for (int i = 0; i < n; i++) {
        vd.vd.emplace_back(xy(0, i), xy(1, i));
        vf.vf.emplace_back(static_cast<float>(xy(0, i)), static_cast<float>(xy(1, i)));
    }
    out.push_back(vd);
    out.push_back(vf);
    return out;
}

/* The 2xN double points one view of a scene sees. */
inline cv::Mat_<double> to_mat(const std::vector<Eigen::Vector2d> &x)
{
    cv::Mat_<double> m(2, static_cast<int>(x.size()));
    for (size_t i = 0; i < x.size(); i++) {
        m(0, static_cast<int>(i)) = x[i](0);
        m(1, static_cast<int>(i)) = x[i](1);
    }
    return m;
}

inline cv::Mat_<double> to_mat(const Mat34 &P)
{
    cv::Mat_<double> m;
    cv::eigen2cv(Eigen::Matrix<double, 3, 4, Eigen::RowMajor>(P), m);
    return m;
}

inline Mat34 to_eigen(const cv::Mat &P)
{
    cv::Mat_<double> d;
    P.convertTo(d, CV_64F);
    Mat34 m;
    for (int r = 0; r < 3; r++) {
        for (int c = 0; c < 4; c++) {
            m(r, c) = d(r, c);
        }
    }
    return m;
}

/* 4xN homogeneous (any depth) to 3xN Euclidean, in double. */
inline cv::Mat_<double> euclidean(const cv::Mat &h)
{
    cv::Mat_<double> d;
    h.convertTo(d, CV_64F);
    cv::Mat_<double> e(3, d.cols);
    for (int i = 0; i < d.cols; i++) {
        for (int r = 0; r < 3; r++) {
            e(r, i) = d(r, i) / d(3, i);
        }
    }
    return e;
}

/* max_i ||a_i - b_i|| / ||b_i|| over the columns; NaN propagates. */
inline double max_relative_difference(const cv::Mat_<double> &a, const cv::Mat_<double> &b)
{
    double worst = 0.0;
    for (int i = 0; i < a.cols; i++) {
        const double d = cv::norm(a.col(i) - b.col(i));
        const double r = d / cv::norm(b.col(i));
        if (!(r <= worst)) {
            worst = r; // also takes NaN, which then stays
            if (std::isnan(r)) {
                return r;
            }
        }
    }
    return worst;
}

/* Squared pixel distance between x and the projection of the Euclidean X. */
inline double reprojection_px2(const cv::Mat_<double> &P, double X, double Y, double Z, double x,
                               double y)
{
    const double u = P(0, 0) * X + P(0, 1) * Y + P(0, 2) * Z + P(0, 3);
    const double v = P(1, 0) * X + P(1, 1) * Y + P(1, 2) * Z + P(1, 3);
    const double w = P(2, 0) * X + P(2, 1) * Y + P(2, 2) * Z + P(2, 3);
    const double dx = u / w - x, dy = v / w - y;
    return dx * dx + dy * dy;
}

/* Sum over views of the squared reprojection error of point i of the 3xN
 * Euclidean points X. */
inline double total_reprojection_px2(const std::vector<cv::Mat_<double>> &P,
                                     const std::vector<cv::Mat_<double>> &x,
                                     const cv::Mat_<double> &X, int i)
{
    double e = 0.0;
    for (size_t k = 0; k < P.size(); k++) {
        e += reprojection_px2(P[k], X(0, i), X(1, i), X(2, i), x[k](0, i), x[k](1, i));
    }
    return e;
}

} // namespace optri_test

#endif
