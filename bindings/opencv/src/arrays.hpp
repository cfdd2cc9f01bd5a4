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
 * Nx2, 3xN and other shapes, and NaN/Inf coordinates. */
Points readPoints(const cv::Mat &m, int type, const char *fn, const std::string &name);

/* Read and check one 3x4 CV_32F/CV_64F projection matrix into P. */
void readCamera(const cv::Mat &m, const char *fn, const std::string &name, double P[3][4]);

/* Build the rig; on failure throw, naming the matrix the core blames
 * (names[rig.bad_camera]).  For the optimal method a rig whose camera
 * centres coincide is refused too: no point of it is determined. */
void initRig(optri_rig_t &rig, int n_views, const double P[][3][4], double f0,
             optri_method_t method, const char *fn, const std::vector<std::string> &names);

/* The core options for the public options struct. */
optri_options_t coreOptions(const TriangulationOptions &options);

/* True when the core answers OPTRI_ERR_UNSUPPORTED to opt for this rig (the
 * optimal method with more views than it serves), asked on the first point. */
bool coreRefuses(const optri_rig_t &rig, const optri_options_t &opt,
                 const std::vector<Points> &views);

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
void writeReports(const std::vector<double> &err, const std::vector<int> &status,
                  const std::vector<int> &iters, cv::OutputArray errors, cv::OutputArray statuses,
                  cv::OutputArray iterations);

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
    const int nv = static_cast<int>(views.size());
    const int n = views.empty() ? 0 : views[0].n();
    std::vector<double> x(static_cast<size_t>(kChunk) * nv * 2);
    std::vector<optri_result_t> res(kChunk);
    for (int start = 0; start < n; start += kChunk) {
        const int m = std::min<int>(kChunk, n - start);
        for (int i = 0; i < m; i++) {
            for (int k = 0; k < nv; k++) {
                x[(static_cast<size_t>(i) * nv + k) * 2 + 0] = views[k].xy(0, start + i);
                x[(static_cast<size_t>(i) * nv + k) * 2 + 1] = views[k].xy(1, start + i);
            }
        }
        const optri_status_t s =
            optri_rig_triangulate_batch(&rig, &opt, static_cast<size_t>(m),
                                        reinterpret_cast<const double(*)[2]>(x.data()), res.data());
        if (s == OPTRI_ERR_OPTION) {
            throwStatus(s, fn,
                        "options refused (maxIterations must be >= 1, tol finite and >= 0, "
                        "threads >= 0)");
        }
        if (s < 0) {
            throwStatus(s, fn, "the core refused the batch");
        }
        for (int i = 0; i < m; i++) {
            if (res[i].status < 0) {
                throwStatus(res[i].status, fn, "point " + std::to_string(start + i));
            }
            sink(start + i, res[i]);
        }
    }
}

} // namespace detail
} // namespace optri

#endif /* OPTRI_OPENCV_ARRAYS_HPP */
