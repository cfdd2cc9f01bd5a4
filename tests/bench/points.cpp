#include "points.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>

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

optri_rig_t make_rig(const ViewSet &s)
{
    double P[OPTRI_MAX_VIEWS][3][4];
    for (int k = 0; k < s.views(); k++) {
        optri_test::to_array(s.P[k], P[k]);
    }
    optri_rig_t rig;
    const optri_status_t st = optri_rig_init(&rig, s.views(), P, OPTRI_DEFAULT_F0);
    if (st != OPTRI_OK) {
        throw std::runtime_error(std::string("optri_rig_init: ") + optri_status_str(st));
    }
    return rig;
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

/* n points drawn by point (default: the unit cube), seen by P with
 * N(0, sigma^2) noise. */
ViewSet noisy_view_set(
    const std::vector<Mat34> &P, size_t n, double sigma, std::uint64_t seed,
    const std::function<Eigen::Vector3d(optri_test::Rng &)> &point = [](optri_test::Rng &r) {
        return r.in_cube(1.0);
    })
{
    optri_test::Rng rng(seed);
    std::vector<std::vector<Eigen::Vector2d>> obs(n);
    for (size_t i = 0; i < n; i++) {
        const Eigen::Vector3d X = point(rng);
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

ViewSet ring_points(int v, size_t n, double sigma, std::uint64_t seed)
{
    const optri_test::Intrinsics in = bench_intrinsics();
    const Eigen::Vector3d up(0.0, -1.0, 0.0);
    std::vector<Mat34> P;
    for (int k = 0; k < v; k++) {
        const double a = 1.1 * std::sin(2.4 * k + 0.6), e = 0.35 * std::cos(3.1 * k);
        const double d = 5.5 + 0.5 * (1.0 + std::sin(1.7 * k));
        const Eigen::Vector3d C(d * std::sin(a) * std::cos(e), d * std::sin(e),
                                -d * std::cos(a) * std::cos(e));
        const Eigen::Vector3d target(0.1 * std::sin(k), 0.1 * std::cos(2.0 * k), 0.0);
        P.push_back(optri_test::look_at_camera(in, C, target, up));
    }
    return noisy_view_set(P, n, sigma, seed);
}

ViewSet forward_points(int v, size_t n, double sigma, std::uint64_t seed)
{
    const optri_test::Intrinsics in = bench_intrinsics();
    const Eigen::Vector3d up(0.0, -1.0, 0.0), w(0.0, 0.0, 1.0);
    std::vector<Mat34> P;
    for (int k = 0; k < v; k++) {
        const Eigen::Vector3d C = -0.5 * k * w;
        const Eigen::Vector3d tilt(0.2 * std::sin(1.3 * k), 0.2 * std::cos(2.1 * k), 0.0);
        P.push_back(optri_test::look_at_camera(in, C, C + 10.0 * w + tilt, up));
    }
    return noisy_view_set(P, n, sigma, seed, [](optri_test::Rng &r) {
        const double z = r.uniform(5.0, 15.0), a = r.uniform(0.0, 1.0) * M_PI / 180.0,
                     phi = r.uniform(0.0, 2.0 * M_PI);
        return Eigen::Vector3d(z * std::tan(a) * std::cos(phi), z * std::tan(a) * std::sin(phi), z);
    });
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
