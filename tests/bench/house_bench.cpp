/*
 * house_bench.cpp -- the Oxford VGG Model House: real corners (with real
 * noise and a few outliers) and real cameras.  Times optri's drop-in against
 * cv::triangulatePoints on the tracks seen in views 0, 1 (two views) and
 * 0, 1, 2 (three views), and prints the reprojection error each reaches.
 *
 * A track set is a few hundred points, so one timed run calls each function
 * on the whole set again and again until it has seen Options::house_points
 * points: a call on a real-sized input, per-call overhead included.
 */
#include <cstdio>
#include <exception>
#include <functional>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

#include <optri/opencv.hpp>

#include "bench.hpp"
#include "house.h"
#include "points.hpp"
#include "report.hpp"
#include "timing.hpp"

namespace optri_bench
{

namespace
{

const char kHouse2[] = "Model House, views 0, 1";
const char kHouse3[] = "Model House, views 0, 1, 2";

/* The tracks observed in every one of `views`, as a ViewSet of those views. */
ViewSet house_tracks(const optri_test::House &h, const std::vector<int> &views)
{
    std::vector<optri_test::Mat34> P;
    for (int v : views) {
        P.push_back(h.P[v]);
    }
    std::vector<std::vector<Eigen::Vector2d>> obs;
    for (size_t t = 0; t < h.tracks.size(); t++) {
        bool seen = true;
        for (int v : views) {
            seen = seen && h.tracks[t][v] >= 0;
        }
        if (!seen) {
            continue;
        }
        obs.emplace_back();
        for (int v : views) {
            obs.back().push_back(h.observation(t, v));
        }
    }
    return make_view_set(P, obs);
}

size_t calls_for(size_t target_points, size_t n)
{
    return n == 0 ? 0 : (target_points + n - 1) / n;
}

} // namespace

bool run_house(const Options &o)
{
    optri_test::House h;
    try {
        h = optri_test::load_house(o.house_dir);
    } catch (const std::exception &e) {
        std::printf("\nModel House: skipped, cannot read %s (%s)\n", o.house_dir.c_str(), e.what());
        return false;
    }
    const ViewSet h2 = house_tracks(h, {0, 1});
    const ViewSet h3 = house_tracks(h, {0, 1, 2});
    const ViewSet h3_01 = select_views(h3, 0, 2);
    if (h2.n == 0 || h3.n == 0) {
        std::printf("\nModel House: skipped, no tracks in views 0, 1 (2) or 0, 1, 2 (3)\n");
        return false;
    }
    const size_t k2 = calls_for(o.house_points, h2.n);
    const size_t k3 = calls_for(o.house_points, h3.n);
    std::printf("\nModel House (%s): %zu tracks in views 0, 1 (%zu calls per run), %zu tracks in "
                "views 0, 1, 2 (%zu calls per run)\n",
                o.house_dir.c_str(), h2.n, k2, h3.n, k3);

    cv::Mat o2, c2, o3, l3, c3;
    optri::TriangulationOptions linear;
    linear.method = optri::Method::Linear;
    std::vector<Contender> cs;
    auto add = [&cs](const char *group, const std::string &id, const std::string &label, size_t n,
                     std::function<void(Laps &)> run) {
        return add_contender(cs, group, id, label, n, std::move(run));
    };
    add(kHouse2, "h2o", "optri::triangulatePoints, two-view form", k2 * h2.n, [&](Laps &) {
        for (size_t i = 0; i < k2; i++) {
            optri::triangulatePoints(h2.cvP[0], h2.cvP[1], h2.pts[0], h2.pts[1], o2);
        }
    });
    add(kHouse2, "h2cv", "cv::triangulatePoints", k2 * h2.n, [&](Laps &) {
        for (size_t i = 0; i < k2; i++) {
            cv::triangulatePoints(h2.cvP[0], h2.cvP[1], h2.pts[0], h2.pts[1], c2);
        }
    });
    add(kHouse3, "h3o", "optri::triangulatePoints, N-view form, optimal", k3 * h3.n, [&](Laps &) {
        for (size_t i = 0; i < k3; i++) {
            optri::triangulatePoints(h3.pts, h3.cvP, o3);
        }
    });
    add(kHouse3, "h3l", "optri::triangulatePoints, N-view form, Method::Linear", k3 * h3.n,
        [&](Laps &) {
            for (size_t i = 0; i < k3; i++) {
                optri::triangulatePoints(h3.pts, h3.cvP, l3, linear);
            }
        });
    add(kHouse3, "h3cv", "cv::triangulatePoints on views 0, 1", k3 * h3.n, [&](Laps &) {
        for (size_t i = 0; i < k3; i++) {
            cv::triangulatePoints(h3.cvP[0], h3.cvP[1], h3.pts[0], h3.pts[1], c3);
        }
    });

    std::fflush(stdout);
    const std::vector<Row> rows = run_interleaved(cs, o.reps);
    print_table(rows, kHouse2, "h2cv", "cv::triangulatePoints");
    print_table(rows, kHouse3, "h3cv", "cv::triangulatePoints");
    std::printf(
        "\nModel House ratios (real-sized calls; the targets apply to the synthetic run):\n");
    std::printf("  %-80s %7.3f\n", "2 views: optri::triangulatePoints / cv::triangulatePoints",
                row(rows, "h2o").median / row(rows, "h2cv").median);
    std::printf("  %-80s %7.3f\n",
                "3 views: optri::triangulatePoints (N-view) / cv::triangulatePoints (2 views)",
                row(rows, "h3o").median / row(rows, "h3cv").median);

    // The outputs of the last timed call: err_px2 computed here.
    std::printf("\nModel House accuracy: mean err_px2 (summed squared reprojection error over "
                "the views, per track)\n\n");
    std::printf("| estimate | views | tracks | mean err_px2 |\n|---|---|---:|---:|\n");
    std::printf("| optri::triangulatePoints (optimal) | 0, 1 | %zu | %.4f |\n", h2.n,
                mean_err_px2(h2, o2));
    std::printf("| cv::triangulatePoints | 0, 1 | %zu | %.4f |\n", h2.n, mean_err_px2(h2, c2));
    std::printf("| optri::triangulatePoints (optimal) | 0, 1, 2 | %zu | %.4f |\n", h3.n,
                mean_err_px2(h3, o3));
    std::printf("| optri::triangulatePoints (Method::Linear, DLT of 3 views) | 0, 1, 2 | %zu | "
                "%.4f |\n",
                h3.n, mean_err_px2(h3, l3));
    std::printf("| cv::triangulatePoints (views 0, 1), reprojected into 3 | 0, 1, 2 | %zu | "
                "%.4f |\n",
                h3.n, mean_err_px2(h3, c3));
    std::printf("| cv::triangulatePoints (views 0, 1), error in views 0, 1 only | 0, 1 | %zu | "
                "%.4f |\n",
                h3.n, mean_err_px2(h3_01, c3));
    return true;
}

} // namespace optri_bench
