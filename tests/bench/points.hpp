/*
 * points.hpp -- the benchmark's inputs: cameras and noisy observations, held
 * in every layout the contenders take, built once so that no contender pays
 * for a conversion the others do not.
 */
#ifndef OPTRI_BENCH_POINTS_HPP
#define OPTRI_BENCH_POINTS_HPP

#include <cstddef>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include <optri/optri.h>

#include "camera.h"

namespace optri_bench
{

struct ViewSet {
    std::vector<optri_test::Mat34> P; // pixel projection matrices
    size_t n = 0;                     // points
    /* optri's batch layout: point i, view k at x[(i * views + k) * 2]. */
    std::vector<double> x;
    std::vector<cv::Mat> cvP;   // 3x4 CV_64F, one per view
    std::vector<cv::Mat> pts;   // 2xN CV_64F, one per view (triangulatePoints)
    std::vector<cv::Mat> pts_c; // 1xN CV_64FC2, one per view (correctMatches)

    int views() const { return static_cast<int>(P.size()); }
    const double (*batch() const)[2] { return reinterpret_cast<const double(*)[2]>(x.data()); }
};

/* Fills every layout from P and the pixel points obs[i][k]. */
ViewSet make_view_set(const std::vector<optri_test::Mat34> &P,
                      const std::vector<std::vector<Eigen::Vector2d>> &obs);

/* The same points seen by views first .. first + count - 1 only. */
ViewSet select_views(const ViewSet &s, int first, int count);

/*
 * Three cameras in general position around a unit cube of points: centres
 * 5.5 .. 6.5 units away, not collinear, optical axes converging on slightly
 * different points (so that no two image planes are parallel and the
 * epipoles are finite), f = 800 px, 1024 x 768 images.  n points uniform in
 * the cube, N(0, sigma^2) pixel noise on each coordinate.
 */
ViewSet general_position_points(size_t n, double sigma, std::uint64_t seed);

/*
 * v cameras (2 .. 16) around the same unit cube of points, f = 800 px,
 * centres 5.5 .. 6.5 units away on a spiral over +-63 degrees of azimuth and
 * +-20 of elevation, so that the first two are already a good pair and each
 * later one adds a new direction; each looks at a point near the cube's
 * centre.  n points, N(0, sigma^2) noise.
 */
ViewSet ring_points(int v, size_t n, double sigma, std::uint64_t seed);

/*
 * Forward motion, the hard family of issue 9: v cameras (2 .. 16) 0.5 apart
 * on one line, each looking along it (within 1.3 degrees), points 5 .. 15
 * ahead within 1 degree of the line; n points, N(0, sigma^2) noise.
 */
ViewSet forward_points(int v, size_t n, double sigma, std::uint64_t seed);

/* A rectified pair: equal K and R, centres displaced along the image x axis
 * (epipolar lines are image rows), same cube and noise. */
ViewSet rectified_pair_points(size_t n, double sigma, std::uint64_t seed);

/* Caller-owned outputs of the lean batch (optri_rig_triangulate_points):
 * X, E, status and iterations of n points. */
struct LeanOut {
    std::vector<double> X, E;
    std::vector<optri_status_t> status;
    std::vector<int> iterations;
    explicit LeanOut(size_t n) : X(3 * n), E(n), status(n), iterations(n) {}
    optri_points_out_t out()
    {
        optri_points_out_t o = {};
        o.X_world = reinterpret_cast<double(*)[3]>(X.data());
        o.err_px2 = E.data();
        o.status = status.data();
        o.iterations = iterations.data();
        return o;
    }
};

/* The rig of the set's cameras (f0 = OPTRI_DEFAULT_F0); throws
 * std::runtime_error naming the status if optri_rig_init refuses it. */
optri_rig_t make_rig(const ViewSet &s);

/* F of views 0 and 1 in OpenCV's convention, x1^T F x0 = 0 (pixels). */
cv::Mat opencv_fundamental(const ViewSet &s);

/* Largest |x1^T F x0| / (|x1| |F x0|) over the noise-free projections of a
 * few points: a check that F is the right way round, before correctMatches
 * is timed with it. */
double epipolar_check(const ViewSet &s, const cv::Mat &F);

/* Mean over points of sum over the set's views of ||x_k - pi(P_k X_i)||^2,
 * pixels^2, computed here from the 3-D points: X is a 3xN or 4xN
 * (homogeneous) single-channel matrix, or the X_world of the first n
 * results of a batch call. */
double mean_err_px2(const ViewSet &s, const cv::Mat &X);
double mean_err_px2(const ViewSet &s, const optri_result_t *res, size_t n);

} // namespace optri_bench

#endif
