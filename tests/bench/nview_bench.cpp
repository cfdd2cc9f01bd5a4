/*
 * nview_bench.cpp -- issue 9's measurement: per-point time of optri's
 * optimal and linear methods against the number of views, full tracks and
 * partial ones, beside cv::triangulatePoints in the same run, through the
 * lean batch call (optri_rig_triangulate_points: X, E, status and
 * iterations only).  The two- and three-view rows of the classic batch are
 * timed here too, on the same footing, to show what the lean output costs
 * and saves.
 */
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include <optri/optri.h>

#include "bench.hpp"
#include "points.hpp"
#include "random.h"
#include "report.hpp"
#include "timing.hpp"

namespace optri_bench
{

namespace
{

const char kNView[] = "optri core, lean batch (optri_rig_triangulate_points), one thread";
const char kRef[] = "OpenCV " CV_VERSION ", views 0, 1 of the same points";

} // namespace

int run_nview(const Options &o)
{
    const size_t n = o.nview_points;
    static const int counts[] = {2, 3, 4, 6, 8, 10, 12, 16};
    std::vector<int> views;
    for (int v : counts) {
        if (v <= OPTRI_MAX_VIEWS) {
            views.push_back(v);
        }
    }
    // One rig of the largest count; each smaller set is its first v views,
    // so every row sees the same points.
    const ViewSet all = ring_points(views.back(), n, o.sigma, 20240901);
    std::vector<ViewSet> sets;
    std::vector<optri_rig_t> rigs;
    for (int v : views) {
        sets.push_back(select_views(all, 0, v));
        rigs.push_back(make_rig(sets.back()));
    }
    // Partial tracks: each point misses each view with probability 1/2
    // (one draw per point and view, shared by every count), keeping at
    // least two: views 0 and 1 when the draw leaves fewer of the first v.
    optri_test::Rng rng(31);
    std::vector<uint32_t> draw(n);
    for (size_t i = 0; i < n; i++) {
        for (int k = 0; k < views.back(); k++) {
            draw[i] |= rng.uniform() < 0.5 ? 0u : 1u << k;
        }
    }
    std::vector<std::vector<uint32_t>> masks(views.size());
    for (size_t s = 0; s < views.size(); s++) {
        const uint32_t full = views[s] < 32 ? (1u << views[s]) - 1u : ~0u;
        for (size_t i = 0; i < n; i++) {
            const uint32_t m = draw[i] & full;
            masks[s].push_back(__builtin_popcount(m) >= 2 ? m : m | 0x3u);
        }
    }

    std::vector<Contender> cs;
    std::vector<LeanOut> outs;
    outs.reserve(3 * views.size() + 6);
    for (size_t s = 0; s < views.size(); s++) {
        const int v = views[s];
        const optri_rig_t *r = &rigs[s];
        const ViewSet *sp = &sets[s];
        for (int kind = 0; kind < 3; kind++) {
            if (kind == 1 && v == 2) {
                continue; // two views have no partial track
            }
            optri_options_t opt = optri_options_default();
            opt.method = kind == 2 ? OPTRI_METHOD_LINEAR : OPTRI_METHOD_OPTIMAL;
            outs.emplace_back(n);
            const optri_points_out_t out = outs.back().out();
            const uint32_t *m = kind == 1 ? masks[s].data() : nullptr;
            const std::string what = kind == 0   ? "optimal, full tracks"
                                     : kind == 1 ? "optimal, partial tracks (half the views)"
                                                 : "linear, full tracks";
            add_contender(cs, kNView, "n" + std::to_string(v) + "k" + std::to_string(kind),
                          std::to_string(v) + " views, " + what, n, [r, opt, sp, m, out](Laps &) {
                              optri_rig_triangulate_points(r, &opt, sp->n, sp->batch(), m, &out);
                          });
        }
    }
    // Forward motion (the hard family: most points are not certified at
    // once and go through the rescue), fewer points.
    const size_t nf = std::min<size_t>(n, 1000);
    std::vector<int> fviews;
    for (int v : {4, 10, 16}) {
        if (v <= OPTRI_MAX_VIEWS) {
            fviews.push_back(v);
        }
    }
    std::vector<ViewSet> fsets;
    std::vector<optri_rig_t> frigs;
    fsets.reserve(fviews.size());
    frigs.reserve(fviews.size());
    for (int v : fviews) {
        fsets.push_back(forward_points(v, nf, o.sigma, 20240902 + (uint64_t)v));
        frigs.push_back(make_rig(fsets.back()));
    }
    for (size_t s = 0; s < fviews.size(); s++) {
        const optri_rig_t *r = &frigs[s];
        const ViewSet *sp = &fsets[s];
        for (int kind : {0, 2}) {
            optri_options_t opt = optri_options_default();
            opt.method = kind == 2 ? OPTRI_METHOD_LINEAR : OPTRI_METHOD_OPTIMAL;
            outs.emplace_back(nf);
            const optri_points_out_t out = outs.back().out();
            add_contender(cs, kNView, "f" + std::to_string(fviews[s]) + "k" + std::to_string(kind),
                          std::to_string(fviews[s]) + " views, " + (kind ? "linear" : "optimal") +
                              ", forward motion",
                          nf, [r, opt, sp, out](Laps &) {
                              optri_rig_triangulate_points(r, &opt, sp->n, sp->batch(), nullptr,
                                                           &out);
                          });
        }
    }
    // The classic batch of the speed issue (results of OPTRI_MAX_VIEWS
    // views each), two and three views.
    std::vector<optri_result_t> classic(n);
    for (size_t s = 0; s < 2 && s < views.size(); s++) {
        const optri_rig_t *r = &rigs[s];
        const ViewSet *sp = &sets[s];
        optri_result_t *res = classic.data();
        const optri_options_t opt = optri_options_default();
        add_contender(cs, kNView, "c" + std::to_string(views[s]),
                      std::to_string(views[s]) + " views, optimal, classic batch (optri_result_t)",
                      n, [r, opt, sp, res](Laps &) {
                          optri_rig_triangulate_batch(r, &opt, sp->n, sp->batch(), res);
                      });
    }
    cv::Mat cv_out;
    const ViewSet &two = sets[0];
    add_contender(cs, kRef, "cv", "cv::triangulatePoints", n, [&two, &cv_out](Laps &) {
        cv::triangulatePoints(two.cvP[0], two.cvP[1], two.pts[0], two.pts[1], cv_out);
    });

    std::printf("\nN views: %zu points seen by 2 .. %d cameras around them (the first v of one "
                "rig), sigma = %g px\nTiming %zu contenders: 1 warm-up + %d interleaved "
                "repetitions...\n",
                n, views.back(), o.sigma, cs.size(), o.reps);
    std::fflush(stdout);
    const std::vector<Row> rows = run_interleaved(cs, o.reps);
    print_table(rows, kNView, "cv", "cv::triangulatePoints");
    print_table(rows, kRef, "cv", "cv::triangulatePoints");

    int failed = 0;
    if (OPTRI_MAX_VIEWS >= 10) {
        const Row &r10 = row(rows, "n10k0");
        const bool pass = r10.median <= 5.0;
        std::printf("\nTarget of issue 9 (one core): 10 views optimal, median %.3f us/pt "
                    "(target <= 5) %s   [CPU time: %.3f]\n",
                    r10.median, pass ? "PASS" : "FAIL", r10.cpu_median);
        failed += !pass;
    }
    std::printf("Ratios (no target): optimal / linear, same views and points\n");
    for (int v : views) {
        const Row &a = row(rows, "n" + std::to_string(v) + "k0");
        const Row &b = row(rows, "n" + std::to_string(v) + "k2");
        std::printf("  %2d views: %6.3f   [CPU time: %.3f]\n", v, a.median / b.median,
                    a.cpu_median / b.cpu_median);
    }

    // Untimed: one more run for the statuses and errors.
    std::printf("\nAccuracy and statuses (untimed; mean err_px2 over the points that are "
                "OPTRI_OK in both methods; the optimum averages about sigma^2 (2n - 3)):\n\n");
    std::printf("| views | tracks | optimal mean err_px2 | linear mean err_px2 | optimal not OK |"
                " iterations, mean |\n|---:|---|---:|---:|---:|---:|\n");
    struct Case {
        int views;
        const char *tracks;
        const optri_rig_t *rig;
        const ViewSet *set;
        const uint32_t *mask;
    };
    std::vector<Case> cases;
    for (size_t s = 0; s < views.size(); s++) {
        cases.push_back({views[s], "full", &rigs[s], &sets[s], nullptr});
        if (views[s] > 2) {
            cases.push_back({views[s], "partial", &rigs[s], &sets[s], masks[s].data()});
        }
    }
    for (size_t s = 0; s < fviews.size(); s++) {
        cases.push_back({fviews[s], "forward motion", &frigs[s], &fsets[s], nullptr});
    }
    for (const Case &c : cases) {
        const size_t m = c.set->n;
        LeanOut a(m), b(m);
        optri_options_t opt = optri_options_default();
        const optri_points_out_t oa = a.out(), ob = b.out();
        optri_rig_triangulate_points(c.rig, &opt, m, c.set->batch(), c.mask, &oa);
        opt.method = OPTRI_METHOD_LINEAR;
        optri_rig_triangulate_points(c.rig, &opt, m, c.set->batch(), c.mask, &ob);
        double ea = 0.0, eb = 0.0, it = 0.0;
        size_t both = 0, bad = 0;
        std::map<std::string, size_t> why; // the statuses of the others
        for (size_t i = 0; i < m; i++) {
            if (a.status[i] != OPTRI_OK) {
                ++bad, ++why[optri_status_str(a.status[i])];
            }
            it += a.iterations[i];
            if (a.status[i] == OPTRI_OK && b.status[i] == OPTRI_OK) {
                ea += a.E[i], eb += b.E[i], ++both;
            }
        }
        std::string statuses;
        for (const auto &w : why) {
            statuses += (statuses.empty() ? " (" : ", ") + w.first + " " + std::to_string(w.second);
        }
        statuses += statuses.empty() ? "" : ")";
        std::printf("| %d | %s | %.4f | %.4f | %zu of %zu%s | %.2f |\n", c.views, c.tracks,
                    ea / both, eb / both, bad, m, statuses.c_str(), it / static_cast<double>(m));
    }
    return failed;
}

} // namespace optri_bench
