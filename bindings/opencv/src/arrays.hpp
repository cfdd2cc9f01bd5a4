/*
 * arrays.hpp -- reading OpenCV arrays into the plain doubles the core takes,
 * writing results back in the caller's layout, and turning optri statuses
 * into cv::Exception.  Internal to optri::opencv; not installed.
 *
 * Every check throws cv::Exception whose message starts with the public
 * function ("optri::triangulatePoints: ") and names the argument, so that a
 * user can tell which of four look-alike arrays is wrong.
 */
#ifndef OPTRI_OPENCV_ARRAYS_HPP
#define OPTRI_OPENCV_ARRAYS_HPP

#include <algorithm>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "optri/opencv.hpp"
#include "optri/optri.h"

namespace optri
{
namespace detail
{

/* How a point array was laid out, so that output can mirror it. */
enum class Layout {
    Rows,    /* 2xN single-channel: row 0 holds x, row 1 holds y */
    Channels /* 1xN or Nx1 two-channel, or a vector of points     */
};

/* One view's points, as read. */
struct Points {
    cv::Mat_<double> xy; /* 2xN, row 0 x, row 1 y                            */
    int depth;           /* CV_32F or CV_64F (CV_64F for empty untyped input) */
    Layout layout;
    cv::Size size; /* the caller's rows x cols, for mirroring           */
    int n() const { return xy.cols; }
};

/* Read and check one point array.  m is the array's content, type its
 * declared type (InputArray::type(), which is right even for an empty
 * std::vector whose Mat is untyped).  Refuses integer and half-float depths,
 * Nx2, 3xN and other shapes, and NaN/Inf coordinates -- except, with
 * nan_pairs, a (NaN, NaN) pair: the core's mark of a view the point lacks
 * (the N-view form, as the C API, the CLI and Python read it). */
Points readPoints(const cv::Mat &m, int type, const char *fn, const std::string &name,
                  bool nan_pairs = false);

/* Read and check one 3x4 CV_32F/CV_64F projection matrix into P. */
void readCamera(const cv::Mat &m, const char *fn, const std::string &name, double P[3][4]);

/* Build the rig; on failure throw, naming the matrix the core blames
 * (names[rig.bad_camera]), or options.f0. */
void initRig(optri_rig_t &rig, int n_views, const double P[][3][4], double f0, const char *fn,
             const std::vector<std::string> &names);

/* Throw unless the core serves method on this rig (optri_rig_supports):
 * a rig whose centres determine no point by it, or a view count it does
 * not serve. */
void requireSupported(const optri_rig_t &rig, optri_method_t method, const char *fn);

/* The core options for the public options struct; throws StsOutOfRange
 * naming the field (options.maxIterations, ...) that the core's check
 * refuses, with the core's rule. */
optri_options_t coreOptions(const TriangulationOptions &options, const char *fn);

/* Call f(start, count) for the chunks [start, start + count) that cover
 * 0 .. n - 1, each at most `chunk` long.  The arithmetic is in size_t, so
 * that no index overflows however close n comes to INT_MAX (cv::Mat's
 * limit). */
template <class F> void forEachChunk(int n, int chunk, F f)
{
    const size_t total = n > 0 ? static_cast<size_t>(n) : 0;
    for (size_t start = 0; start < total; start += static_cast<size_t>(chunk)) {
        f(start, std::min(static_cast<size_t>(chunk), total - start));
    }
}

/* Throw the cv::Exception that matches a negative optri status. */
[[noreturn]] void throwStatus(optri_status_t s, const char *fn, const std::string &what);

/* Triangulate n points of views.size() views through the rig, a chunk at a
 * time (the result structs are large; this bounds the scratch memory), and
 * hand each result to sink(i, result).  Caller errors from the core throw. */
template <class Sink>
void triangulateAll(const optri_rig_t &rig, const optri_options_t &opt,
                    const std::vector<Points> &views, const char *fn, Sink sink);

/* Write a 2xN double result into out, in the layout, size and depth of the
 * points it corrects. */
void writePoints(const cv::Mat_<double> &xy, const Points &like, cv::OutputArray out);

/* Write 1xN per-point reports, each only if the caller asked for it. */
/* A 1 x n CV_32S row of v, when out is needed. */
void writeInts(const std::vector<int> &v, cv::OutputArray out);

void writeReports(const std::vector<double> &err, const std::vector<int> &status,
                  const std::vector<int> &iters, const std::vector<double> &angle,
                  cv::OutputArray errors, cv::OutputArray statuses, cv::OutputArray iterations,
                  cv::OutputArray angles);

/* --- template body ----------------------------------------------------- */

/* 16384 results are about 3 MB, which bounds the scratch memory for any N,
 * and enough work that the per-chunk cost (one batch call, which starts and
 * joins the core's threads when options.threads != 1) does not show. */
enum {
    kChunk = 16384
};

template <class Sink>
void triangulateAll(const optri_rig_t &rig, const optri_options_t &opt,
                    const std::vector<Points> &views, const char *fn, Sink sink)
{
    const size_t nv = views.size();
    const int n = views.empty() ? 0 : views[0].n();
    std::vector<double> x(static_cast<size_t>(kChunk) * nv * 2);
    std::vector<optri_result_t> res(kChunk);
    forEachChunk(n, kChunk, [&](size_t start, size_t m) {
        for (size_t i = 0; i < m; i++) {
            const int col = static_cast<int>(start + i);
            for (size_t k = 0; k < nv; k++) {
                x[(i * nv + k) * 2 + 0] = views[k].xy(0, col);
                x[(i * nv + k) * 2 + 1] = views[k].xy(1, col);
            }
        }
        const optri_status_t s = optri_rig_triangulate_batch(
            &rig, &opt, m, reinterpret_cast<const double(*)[2]>(x.data()), res.data());
        if (s < 0) {
            throwStatus(s, fn, "the core refused the batch");
        }
        for (size_t i = 0; i < m; i++) {
            const int col = static_cast<int>(start + i);
            if (res[i].status == OPTRI_ERR_SIZE) {
                CV_Error(cv::Error::StsBadSize,
                         std::string(fn) + ": point " + std::to_string(col) +
                             " is seen in fewer than two views (a (NaN, NaN) pair marks a view "
                             "it lacks; it needs two others)");
            }
            if (res[i].status < 0) {
                throwStatus(res[i].status, fn, "point " + std::to_string(col));
            }
            sink(col, res[i]);
        }
    });
}

} // namespace detail
} // namespace optri

#endif /* OPTRI_OPENCV_ARRAYS_HPP */
