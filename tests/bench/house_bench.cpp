/*
 * house_bench.cpp -- the Oxford VGG Model House: real corners (with real
 * noise and a few outliers) and real cameras.  Times optri's drop-in against
 * cv::triangulatePoints on the tracks seen in views 0, 1 (two views) and
 * 0, 1, 2 (three views), and prints the reprojection error each reaches;
 * then every track with every view it was seen in (3 to 10), on one rig of
 * the ten cameras with a visibility mask: optri's lean batch, optimal and
 * linear, and their distance to the reference points of 3D/house.p3d.
 *
 * A track set is a few hundred points, so one timed run calls each function
 * on the whole set again and again until it has seen Options::house_points
 * points: a call on a real-sized input, per-call overhead included.
 */
#include <cmath>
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
const char kHouseAll[] = "Model House, every observed view of each track (3 to 10), ten-view rig, "
                         "lean batch with a mask";

/* Every track with every view it has: the ten cameras, NaN pairs where a
 * track is not seen, and the mask of each track's views. */
ViewSet house_all_views(const optri_test::House &h, std::vector<uint32_t> &mask)
{
    std::vector<std::vector<Eigen::Vector2d>> obs(h.tracks.size());
    mask.assign(h.tracks.size(), 0u);
    for (size_t t = 0; t < h.tracks.size(); t++) {
        for (size_t v = 0; v < h.P.size(); v++) {
            const bool seen = h.tracks[t][v] >= 0;
            obs[t].push_back(seen ? h.observation(t, static_cast<int>(v))
                                  : Eigen::Vector2d(NAN, NAN));
            mask[t] |= seen ? 1u << v : 0u;
        }
    }
    return make_view_set(h.P, obs);
}

/* Mean err_px2 and RMS distance to house.p3d over the OPTRI_OK tracks. */
struct HouseAccuracy {
    size_t ok = 0;
    double err = 0.0, rms = 0.0;
};

HouseAccuracy house_accuracy(const optri_test::House &h, const LeanOut &r)
{
    const std::vector<double> &X = r.X, &E = r.E;
    const std::vector<optri_status_t> &status = r.status;
    HouseAccuracy a;
    for (size_t t = 0; t < h.tracks.size(); t++) {
        if (status[t] != OPTRI_OK) {
            continue;
        }
        ++a.ok;
        a.err += E[t];
        a.rms +=
            (Eigen::Vector3d(X[3 * t], X[3 * t + 1], X[3 * t + 2]) - h.points[t]).squaredNorm();
    }
    a.err /= static_cast<double>(a.ok);
    a.rms = std::sqrt(a.rms / static_cast<double>(a.ok));
    return a;
}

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

    // Every observed view: needs a rig of all ten cameras.
    std::vector<uint32_t> mask;
    const ViewSet ha = house_all_views(h, mask);
    const bool all_views = ha.views() <= OPTRI_MAX_VIEWS;
    const size_t ka = calls_for(o.house_points, ha.n);
    std::vector<LeanOut> la(2, LeanOut(ha.n));
    optri_rig_t rig_all;
    if (all_views) {
        rig_all = make_rig(ha);
        for (int m = 0; m < 2; m++) {
            const optri_points_out_t out = la[m].out();
            optri_options_t opt = optri_options_default();
            opt.method = m == 0 ? OPTRI_METHOD_OPTIMAL : OPTRI_METHOD_LINEAR;
            const optri_rig_t *r = &rig_all;
            const uint32_t *mk = mask.data();
            add(kHouseAll, m == 0 ? "hao" : "hal",
                m == 0 ? "optri_rig_triangulate_points, optimal"
                       : "optri_rig_triangulate_points, linear",
                ka * ha.n, [r, opt, &ha, mk, out, ka](Laps &) {
                    for (size_t i = 0; i < ka; i++) {
                        optri_rig_triangulate_points(r, &opt, ha.n, ha.batch(), mk, &out);
                    }
                });
        }
    }

    std::fflush(stdout);
    const std::vector<Row> rows = run_interleaved(cs, o.reps);
    print_table(rows, kHouse2, "h2cv", "cv::triangulatePoints");
    print_table(rows, kHouse3, "h3cv", "cv::triangulatePoints");
    if (all_views) {
        print_table(rows, kHouseAll, "h2cv", "cv::triangulatePoints (views 0, 1)");
    }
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
    if (all_views) {
        const HouseAccuracy ao = house_accuracy(h, la[0]);
        const HouseAccuracy al = house_accuracy(h, la[1]);
        size_t not_above = 0;
        for (size_t t = 0; t < ha.n; t++) {
            not_above += la[0].status[t] == OPTRI_OK && la[1].status[t] == OPTRI_OK &&
                         la[0].E[t] <= la[1].E[t];
        }
        std::printf("\nModel House, every observed view (3 to 10) of each of %zu tracks:\n\n"
                    "| estimate | tracks OPTRI_OK | mean err_px2 | RMS distance to house.p3d |\n"
                    "|---|---:|---:|---:|\n"
                    "| optimal | %zu | %.4f | %.5f |\n| linear | %zu | %.4f | %.5f |\n\n"
                    "optimal err_px2 <= linear on %zu of %zu tracks; optimal / linear time %.3f\n",
                    ha.n, ao.ok, ao.err, ao.rms, al.ok, al.err, al.rms, not_above, ha.n,
                    row(rows, "hao").median / row(rows, "hal").median);
    } else {
        std::printf("\nModel House, every observed view: skipped (10 views > OPTRI_MAX_VIEWS %d)\n",
                    OPTRI_MAX_VIEWS);
    }
    return true;
}

} // namespace optri_bench
