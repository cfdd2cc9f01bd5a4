#include "points.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "random.h"

namespace optri_bench
{

using optri_test::Mat34;

ViewSet make_view_set(const std::vector<Mat34> &P,
                      const std::vector<std::vector<Eigen::Vector2d>> &obs)
{
    ViewSet s;
    s.P = P;
    s.n = obs.size();
    const int v = s.views();
    s.x.resize(s.n * v * 2);
    for (int k = 0; k < v; k++) {
        cv::Mat m(3, 4, CV_64F);
        for (int r = 0; r < 3; r++) {
            for (int c = 0; c < 4; c++) {
                m.at<double>(r, c) = P[k](r, c);
            }
        }
        s.cvP.push_back(m);
        s.pts.push_back(cv::Mat(2, static_cast<int>(s.n), CV_64F));
        s.pts_c.push_back(cv::Mat(1, static_cast<int>(s.n), CV_64FC2));
    }
    for (size_t i = 0; i < s.n; i++) {
        for (int k = 0; k < v; k++) {
            const Eigen::Vector2d &p = obs[i][k];
            s.x[(i * v + k) * 2] = p.x();
            s.x[(i * v + k) * 2 + 1] = p.y();
            s.pts[k].at<double>(0, static_cast<int>(i)) = p.x();
            s.pts[k].at<double>(1, static_cast<int>(i)) = p.y();
            s.pts_c[k].at<cv::Vec2d>(0, static_cast<int>(i)) = cv::Vec2d(p.x(), p.y());
        }
    }
    return s;
}

ViewSet select_views(const ViewSet &s, int first, int count)
{
    std::vector<Mat34> P(s.P.begin() + first, s.P.begin() + first + count);
    std::vector<std::vector<Eigen::Vector2d>> obs(s.n);
    const int v = s.views();
    for (size_t i = 0; i < s.n; i++) {
        for (int k = first; k < first + count; k++) {
            obs[i].emplace_back(s.x[(i * v + k) * 2], s.x[(i * v + k) * 2 + 1]);
        }
    }
    return make_view_set(P, obs);
}

namespace
{

optri_test::Intrinsics bench_intrinsics()
{
    optri_test::Intrinsics in;
    in.focal = 800.0;
    in.cx = 512.0;
    in.cy = 384.0;
    return in;
}

ViewSet noisy_view_set(const std::vector<Mat34> &P, size_t n, double sigma, std::uint64_t seed)
{
    optri_test::Rng rng(seed);
    std::vector<std::vector<Eigen::Vector2d>> obs(n);
    for (size_t i = 0; i < n; i++) {
        const Eigen::Vector3d X = rng.in_cube(1.0);
        for (const Mat34 &Pk : P) {
            const Eigen::Vector2d p = optri_test::project(Pk, X);
            obs[i].push_back(p + sigma * Eigen::Vector2d(rng.normal(), rng.normal()));
        }
    }
    return make_view_set(P, obs);
}

} // namespace

ViewSet general_position_points(size_t n, double sigma, std::uint64_t seed)
{
    const optri_test::Intrinsics in = bench_intrinsics();
    const Eigen::Vector3d up(0.0, -1.0, 0.0);
    std::vector<Mat34> P = {
        optri_test::look_at_camera(in, {-2.2, -0.7, -5.6}, {0.10, 0.05, 0.0}, up),
        optri_test::look_at_camera(in, {1.9, -1.3, -5.8}, {-0.05, 0.10, 0.1}, up),
        optri_test::look_at_camera(in, {0.5, 1.8, -6.2}, {0.0, -0.10, -0.1}, up)};
    return noisy_view_set(P, n, sigma, seed);
}

ViewSet rectified_pair_points(size_t n, double sigma, std::uint64_t seed)
{
    const optri_test::Intrinsics in = bench_intrinsics();
    const Eigen::Vector3d up(0.0, -1.0, 0.0);
    const Eigen::Vector3d ahead(0.0, 0.0, 6.0);
    const Eigen::Vector3d c0(-1.0, 0.0, -6.0), c1(1.0, 0.0, -6.0);
    std::vector<Mat34> P = {optri_test::look_at_camera(in, c0, c0 + ahead, up),
                            optri_test::look_at_camera(in, c1, c1 + ahead, up)};
    return noisy_view_set(P, n, sigma, seed);
}

cv::Mat opencv_fundamental(const ViewSet &s)
{
    // optri_test::fundamental_matrix gives x0^T F x1 = 0; OpenCV wants the
    // transpose.
    const Eigen::Matrix3d F = optri_test::fundamental_matrix(s.P[0], s.P[1]).transpose();
    cv::Mat m(3, 3, CV_64F);
    for (int r = 0; r < 3; r++) {
        for (int c = 0; c < 3; c++) {
            m.at<double>(r, c) = F(r, c);
        }
    }
    return m;
}

double epipolar_check(const ViewSet &s, const cv::Mat &F)
{
    optri_test::Rng rng(7);
    double worst = 0.0;
    for (int i = 0; i < 100; i++) {
        const Eigen::Vector3d X = rng.in_cube(1.0);
        const Eigen::Vector2d a = optri_test::project(s.P[0], X);
        const Eigen::Vector2d b = optri_test::project(s.P[1], X);
        const cv::Vec3d x0(a.x(), a.y(), 1.0), x1(b.x(), b.y(), 1.0);
        const cv::Mat Fx0 = F * cv::Mat(x0);
        const double r = x1.dot(cv::Vec3d(Fx0)) / (cv::norm(x1) * cv::norm(Fx0));
        worst = std::max(worst, std::fabs(r));
    }
    return worst;
}

namespace
{

double point_err(const ViewSet &s, size_t i, double X, double Y, double Z)
{
    const int v = s.views();
    double e = 0.0;
    for (int k = 0; k < v; k++) {
        const Eigen::Vector3d y = s.P[k].leftCols<3>() * Eigen::Vector3d(X, Y, Z) + s.P[k].col(3);
        const double dx = s.x[(i * v + k) * 2] - y(0) / y(2);
        const double dy = s.x[(i * v + k) * 2 + 1] - y(1) / y(2);
        e += dx * dx + dy * dy;
    }
    return e;
}

} // namespace

double mean_err_px2(const ViewSet &s, const cv::Mat &X)
{
    if (X.cols != static_cast<int>(s.n) || (X.rows != 3 && X.rows != 4) || X.channels() != 1) {
        throw std::invalid_argument("mean_err_px2: X must be 3xN or 4xN");
    }
    cv::Mat d;
    X.convertTo(d, CV_64F);
    double sum = 0.0;
    for (int i = 0; i < d.cols; i++) {
        const double w = d.rows == 4 ? d.at<double>(3, i) : 1.0;
        sum += point_err(s, static_cast<size_t>(i), d.at<double>(0, i) / w, d.at<double>(1, i) / w,
                         d.at<double>(2, i) / w);
    }
    return sum / static_cast<double>(s.n);
}

double mean_err_px2(const ViewSet &s, const optri_result_t *res, size_t n)
{
    double sum = 0.0;
    for (size_t i = 0; i < n; i++) {
        const double *p = res[i].X_world;
        sum += point_err(s, i, p[0], p[1], p[2]);
    }
    return sum / static_cast<double>(n);
}

} // namespace optri_bench
