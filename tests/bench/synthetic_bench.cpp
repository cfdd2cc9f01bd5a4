/*
 * synthetic_bench.cpp -- the measurement: the same noisy points
 * (sigma = 1 px) through optri's batch API, optri's OpenCV drop-in and
 * OpenCV 4.6 itself, interleaved, then the target ratios and, untimed, the
 * mean reprojection error each estimate reaches.
 */
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include <optri/opencv.hpp>
#include <optri/optri.h>

#include "bench.hpp"
#include "points.hpp"
#include "report.hpp"
#include "timing.hpp"

namespace optri_bench
{

namespace
{

const char kCore[] = "optri core: optri_rig_triangulate_batch (one thread unless stated)";
const char kDropIn[] = "optri OpenCV drop-in: optri::triangulatePoints (optimal)";
const char kOpenCV[] = "OpenCV " CV_VERSION ", general-position pair (views 0, 1)";
const char kRectified[] = "Rectified pair (other points, same count and noise)";

optri_options_t core_options(optri_method_t method, optri_solver_t solver, int threads)
{
    optri_options_t o = optri_options_default();
    o.method = method;
    o.solver = solver;
    o.n_threads = threads;
    return o;
}

/* A batch call over the first n points of s.  Everything the lambda uses
 * lives in run_synthetic's frame, which outlives the timing. */
Contender batch(const std::string &id, const std::string &label, const optri_rig_t &rig,
                const optri_options_t &opt, const ViewSet &s, size_t n,
                std::vector<optri_result_t> &res)
{
    Contender c;
    c.id = id;
    c.label = label;
    c.group = kCore;
    c.points = n;
    const optri_rig_t *r = &rig;
    const ViewSet *sp = &s;
    optri_result_t *out = res.data();
    c.run = [r, opt, sp, n, out](Laps &) {
        optri_rig_triangulate_batch(r, &opt, n, sp->batch(), out);
    };
    return c;
}

/* Points whose batch result is not OPTRI_OK. */
size_t not_ok(const std::vector<optri_result_t> &res, size_t n)
{
    size_t k = 0;
    for (size_t i = 0; i < n; i++) {
        k += res[i].status != OPTRI_OK;
    }
    return k;
}

/* max over the first n points of |E_b - E_a| / E_a, E = err_px2. */
double largest_relative_difference(const std::vector<optri_result_t> &a,
                                   const std::vector<optri_result_t> &b, size_t n)
{
    double worst = 0.0;
    for (size_t i = 0; i < n; i++) {
        const double d = std::fabs(b[i].err_px2 - a[i].err_px2) / a[i].err_px2;
        worst = d > worst || d != d ? d : worst; // a NaN must show
    }
    return worst;
}

/* Untimed: one more run of the batch calls, and the errors of the matrices
 * the timed OpenCV-side runs left behind. */
struct Accuracy {
    std::string what;
    int views;
    size_t points;
    double err;
    std::string not_ok; // "" when not reported by the contender
};

void print_accuracy(const std::vector<Accuracy> &acc, double sigma)
{
    std::printf("\nAccuracy on the same points (untimed).  err_px2: the summed squared\n"
                "reprojection error over the views, computed here from the 3-D point, averaged\n"
                "over the points.  For Gaussian noise the optimum averages about\n"
                "sigma^2 (2 n - 3) for n views: %.2f px^2 for 2 views, %.2f px^2 for 3.\n\n",
                sigma * sigma, 3 * sigma * sigma);
    std::printf("| estimate | views | points | mean err_px2 | points not OPTRI_OK |\n");
    std::printf("|---|---:|---:|---:|---:|\n");
    for (const Accuracy &a : acc) {
        std::printf("| %s | %d | %zu | %.4f | %s |\n", a.what.c_str(), a.views, a.points, a.err,
                    a.not_ok.empty() ? "-" : a.not_ok.c_str());
    }
}

} // namespace

int run_synthetic(const Options &o)
{
    const ViewSet g3 = general_position_points(o.points, o.sigma, 20240501);
    const ViewSet g2 = select_views(g3, 0, 2);
    const ViewSet r2 = rectified_pair_points(o.points, o.sigma, 20240502);
    const cv::Mat F = opencv_fundamental(g2);
    const cv::Mat Fr = opencv_fundamental(r2);
    // A wrong-way-round F would time cv::correctMatches on nonsense.
    const double fcheck = std::max(epipolar_check(g2, F), epipolar_check(r2, Fr));
    std::printf("F (OpenCV convention x1^T F x0 = 0) checked on exact projections: "
                "max |x1^T F x0| / (|x1| |F x0|) = %.1e\n",
                fcheck);
    if (!(fcheck < 1e-9)) {
        throw std::runtime_error("the fundamental matrix fails its epipolar check");
    }
    const size_t np = std::min(o.slow_points, o.points);

    const optri_rig_t rig2 = make_rig(g2);
    const optri_rig_t rig3 = make_rig(g3);
    std::vector<optri_result_t> res(o.points);

    const optri_method_t OPT = OPTRI_METHOD_OPTIMAL, LIN = OPTRI_METHOD_LINEAR;
    const optri_solver_t FAST = OPTRI_SOLVER_FAST;
    std::vector<Contender> cs;
    cs.push_back(
        batch("b2", "2 views, optimal", rig2, core_options(OPT, FAST, 1), g2, o.points, res));
    cs.push_back(
        batch("b2lin", "2 views, linear", rig2, core_options(LIN, FAST, 1), g2, o.points, res));
    cs.push_back(batch("b3", "3 views, optimal, OPTRI_SOLVER_FAST (default)", rig3,
                       core_options(OPT, FAST, 1), g3, o.points, res));
    cs.push_back(batch("b3normal",
                       "3 views, optimal, OPTRI_SOLVER_NORMAL (6x6; first " + std::to_string(np) +
                           " points)",
                       rig3, core_options(OPT, OPTRI_SOLVER_NORMAL, 1), g3, np, res));
    cs.push_back(
        batch("b3paper",
              "3 views, optimal, OPTRI_SOLVER_PAPER (9x9; first " + std::to_string(np) + " points)",
              rig3, core_options(OPT, OPTRI_SOLVER_PAPER, 1), g3, np, res));
    cs.push_back(
        batch("b3lin", "3 views, linear", rig3, core_options(LIN, FAST, 1), g3, o.points, res));
    cs.push_back(batch("b2t2", "2 views, optimal, 2 threads", rig2, core_options(OPT, FAST, 2), g2,
                       o.points, res));
    cs.push_back(batch("b3t2", "3 views, optimal, FAST, 2 threads", rig3,
                       core_options(OPT, FAST, 2), g3, o.points, res));

    // Outputs persist across repetitions, so every contender reuses its
    // buffers from the second call on, as a caller in a loop would.
    cv::Mat out2, out3, cv_out, cm0, cm1, cm_out, r_out, rcm0, rcm1, rcm_out, r_optri;
    auto add = [&cs](const char *group, const std::string &id, const std::string &label, size_t n,
                     std::function<void(Laps &)> run) {
        return add_contender(cs, group, id, label, n, std::move(run));
    };
    add(kDropIn, "o2", "two-view form, views 0, 1", o.points, [&](Laps &) {
        optri::triangulatePoints(g3.cvP[0], g3.cvP[1], g3.pts[0], g3.pts[1], out2);
    });
    add(kDropIn, "o3", "N-view form, 3 views", o.points,
        [&](Laps &) { optri::triangulatePoints(g3.pts, g3.cvP, out3); });
    add(kOpenCV, "cv", "cv::triangulatePoints", o.points,
        [&](Laps &) { cv::triangulatePoints(g3.cvP[0], g3.cvP[1], g3.pts[0], g3.pts[1], cv_out); });
    add(kOpenCV, "cmtri", "cv::correctMatches + cv::triangulatePoints", o.points, [&](Laps &l) {
        cv::correctMatches(F, g3.pts_c[0], g3.pts_c[1], cm0, cm1);
        l.mark();
        cv::triangulatePoints(g3.cvP[0], g3.cvP[1], cm0, cm1, cm_out);
    })->steps = {{"cm", "cv::correctMatches"}};
    add(kRectified, "rcv", "cv::triangulatePoints", o.points,
        [&](Laps &) { cv::triangulatePoints(r2.cvP[0], r2.cvP[1], r2.pts[0], r2.pts[1], r_out); });
    add(kRectified, "rcmtri", "cv::correctMatches + cv::triangulatePoints", o.points, [&](Laps &l) {
        cv::correctMatches(Fr, r2.pts_c[0], r2.pts_c[1], rcm0, rcm1);
        l.mark();
        cv::triangulatePoints(r2.cvP[0], r2.cvP[1], rcm0, rcm1, rcm_out);
    })->steps = {{"rcm", "cv::correctMatches"}};
    add(kRectified, "ro2", "optri::triangulatePoints, two-view form", o.points, [&](Laps &) {
        optri::triangulatePoints(r2.cvP[0], r2.cvP[1], r2.pts[0], r2.pts[1], r_optri);
    });

    std::printf("Timing %zu contenders: 1 warm-up + %d interleaved repetitions...\n", cs.size(),
                o.reps);
    std::fflush(stdout);
    const std::vector<Row> rows = run_interleaved(cs, o.reps);

    print_table(rows, kCore, "cv", "cv::triangulatePoints");
    print_table(rows, kDropIn, "cv", "cv::triangulatePoints");
    print_table(rows, kOpenCV, "cv", "cv::triangulatePoints");
    print_table(rows, kRectified, "rcv", "cv::triangulatePoints (rectified)");

    std::printf("\nTargets of issue 5 (ratios of median per-point times, one process, same "
                "points):\n");
    const std::vector<Target> targets = {
        {"3 views: optri::triangulatePoints (N-view, 3 views) / cv::triangulatePoints", "o3", "cv",
         2.0, true, true},
        {"2 views: optri::triangulatePoints / cv::triangulatePoints", "o2", "cv", 0.3, true, true},
        {"2 views: optri::triangulatePoints / (cv::correctMatches + cv::triangulatePoints)", "o2",
         "cmtri", 0.02, true, true},
        {"batch, 3 views optimal: speed-up of 2 threads over 1", "b3", "b3t2", 1.8, false, false},
        {"batch, 2 views optimal: speed-up of 2 threads over 1", "b2", "b2t2", 1.8, false, false},
    };
    int failed = 0;
    for (const Target &t : targets) {
        failed += !print_target(rows, t);
    }
    std::printf("Other ratios (no target):\n");
    const std::vector<Target> info = {
        {"batch 3 views optimal (FAST) / cv::triangulatePoints", "b3", "cv", 0.0, false, false},
        {"batch 2 views optimal / cv::triangulatePoints", "b2", "cv", 0.0, false, false},
        {"OPTRI_SOLVER_NORMAL / OPTRI_SOLVER_FAST (3 views)", "b3normal", "b3", 0.0, false, false},
        {"OPTRI_SOLVER_PAPER / OPTRI_SOLVER_FAST (3 views)", "b3paper", "b3", 0.0, false, false},
        {"rectified: optri::triangulatePoints / cv::triangulatePoints", "ro2", "rcv", 0.0, false,
         false},
        {"rectified: optri::triangulatePoints / (correctMatches + triangulatePoints)", "ro2",
         "rcmtri", 0.0, false, false},
    };
    for (const Target &t : info) {
        const Row &num = row(rows, t.num), &den = row(rows, t.den);
        std::printf("  %-80s %7.3f   [CPU time: %.3f]\n", t.what.c_str(), num.median / den.median,
                    num.cpu_median / den.cpu_median);
    }

    // ---- accuracy, untimed ------------------------------------------------
    std::vector<Accuracy> acc;
    auto core_acc = [&](const std::string &what, const optri_rig_t &rig, const ViewSet &s,
                        optri_options_t opt, size_t n) {
        optri_rig_triangulate_batch(&rig, &opt, n, s.batch(), res.data());
        acc.push_back(
            {what, s.views(), n, mean_err_px2(s, res.data(), n), std::to_string(not_ok(res, n))});
    };
    core_acc("optri batch, optimal", rig2, g2, core_options(OPT, FAST, 1), o.points);
    core_acc("optri batch, linear", rig2, g2, core_options(LIN, FAST, 1), o.points);
    acc.push_back({"optri::triangulatePoints", 2, o.points, mean_err_px2(g2, out2), ""});
    acc.push_back({"cv::triangulatePoints", 2, o.points, mean_err_px2(g2, cv_out), ""});
    acc.push_back(
        {"cv::correctMatches + cv::triangulatePoints", 2, o.points, mean_err_px2(g2, cm_out), ""});
    core_acc("optri batch, optimal, FAST", rig3, g3, core_options(OPT, FAST, 1), o.points);
    core_acc("optri batch, optimal, FAST (the NORMAL and PAPER points)", rig3, g3,
             core_options(OPT, FAST, 1), np);
    const std::vector<optri_result_t> fast(res.begin(), res.begin() + np);
    core_acc("optri batch, optimal, NORMAL", rig3, g3, core_options(OPT, OPTRI_SOLVER_NORMAL, 1),
             np);
    const double d_normal = largest_relative_difference(fast, res, np);
    core_acc("optri batch, optimal, PAPER", rig3, g3, core_options(OPT, OPTRI_SOLVER_PAPER, 1), np);
    const double d_paper = largest_relative_difference(fast, res, np);
    core_acc("optri batch, linear", rig3, g3, core_options(LIN, FAST, 1), o.points);
    acc.push_back(
        {"optri::triangulatePoints (N-view form)", 3, o.points, mean_err_px2(g3, out3), ""});
    acc.push_back({"cv::triangulatePoints on views 0, 1, reprojected into 3", 3, o.points,
                   mean_err_px2(g3, cv_out), ""});
    print_accuracy(acc, o.sigma);
    std::printf("\nSame optimum, point by point (first %zu points): largest |E - E_FAST| / E_FAST"
                " is %.1e for NORMAL and %.1e for PAPER\n",
                np, d_normal, d_paper);
    return failed;
}

} // namespace optri_bench
