/*
 * handler_test.cpp -- the handler, bytes in and one answer out, against
 * independent oracles:
 *   - noise-free points: raw pixels made by cv::projectPoints (OpenCV's
 *     forward lens model) from known 3-D points come back as those points;
 *   - noisy points: the answer equals the core's batch call on the same
 *     keypoints undistorted by OpenCV run to convergence (1e-13 px) first,
 *     through projection matrices built here with Eigen;
 *   - every message-level failure gets its status, zero points, a reason,
 *     and the header echoed exactly when it could be decoded.
 * Answers are decoded with lcm-gen's C++ decoder.
 */
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/calib3d.hpp>

#include "calibration.hpp"
#include "camera.h"
#include "handler.hpp"
#include "handler_fixture.hpp"
#include "messages.hpp"
#include "optri/optri.h"
#include "random.h"

#include "check_util.h"

using namespace optrid_test;
using optri::points3d_t;

namespace
{

const double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Fixture : HandlerFixture {
    points3d_t answer(const optrid::Handler &h, const std::vector<uint8_t> &bytes,
                      optrid::Outcome *o = nullptr)
    {
        return answer_as<points3d_t>(h, bytes, o);
    }
};

/* Keypoints of scene points in cameras c[0..2]: raw (distorted) pixels,
 * plus Gaussian noise of sigma px. */
std::vector<std::array<double, 6>> keypoints(const std::vector<TestCamera> &cams, const int c[3],
                                             const std::vector<Eigen::Vector3d> &X, double sigma,
                                             uint64_t seed)
{
    optri_test::Rng rng(seed);
    std::vector<std::array<double, 6>> uv;
    for (const auto &x : X) {
        std::array<double, 6> p;
        for (int k = 0; k < 3; ++k) {
            Eigen::Vector2d r = raw_pixel(cams[(size_t)c[k]], x);
            p[(size_t)(2 * k)] = r(0) + sigma * rng.normal();
            p[(size_t)(2 * k + 1)] = r(1) + sigma * rng.normal();
        }
        uv.push_back(p);
    }
    return uv;
}

/* The oracle: float keypoints (as sent) -> OpenCV undistortion to
 * convergence -> the core's batch call through Eigen-built P matrices. */
std::vector<optri_result_t> oracle(const std::vector<TestCamera> &cams, const int c[3],
                                   const std::vector<std::array<double, 6>> &uv,
                                   optri_method_t method = OPTRI_METHOD_OPTIMAL)
{
    const size_t n = uv.size();
    std::vector<double> x(n * 6);
    for (int k = 0; k < 3; ++k) {
        std::vector<Eigen::Vector2d> raw;
        for (size_t i = 0; i < n; ++i)
            raw.emplace_back((double)(float)uv[i][(size_t)(2 * k)],
                             (double)(float)uv[i][(size_t)(2 * k + 1)]);
        std::vector<Eigen::Vector2d> und = undistort_to_convergence(cams[(size_t)c[k]], raw);
        for (size_t i = 0; i < n; ++i) {
            x[(i * 3 + (size_t)k) * 2] = und[i](0);
            x[(i * 3 + (size_t)k) * 2 + 1] = und[i](1);
        }
    }
    double P[3][3][4];
    for (int k = 0; k < 3; ++k)
        optri_test::to_array(cams[(size_t)c[k]].P(), P[k]);
    optri_rig_t rig;
    optri_rig_init(&rig, 3, (const double(*)[3][4])P, OPTRI_DEFAULT_F0);
    optri_options_t opt = optri_options_default();
    opt.method = method;
    std::vector<optri_result_t> res(n);
    optri_rig_triangulate_batch(&rig, &opt, n, reinterpret_cast<const double(*)[2]>(x.data()),
                                res.data());
    return res;
}

optrid::HandlerConfig config(int64_t max_points = 100000)
{
    optrid::HandlerConfig c;
    c.max_points = max_points;
    return c;
}

double dist3(const double *a, const Eigen::Vector3d &b)
{
    return std::sqrt((a[0] - b(0)) * (a[0] - b(0)) + (a[1] - b(1)) * (a[1] - b(1)) +
                     (a[2] - b(2)) * (a[2] - b(2)));
}

} // namespace

START_TEST(noise_free_keypoints_come_back_as_the_scene_points)
{
    Fixture f;
    optrid::Handler h(config(), &f.cache);
    auto X = scene_points(300, 11);
    const int triples[][3] = {{0, 1, 2}, {1, 2, 4}, {5, 2, 3}, {4, 5, 0}};
    for (const auto &c : triples) {
        auto uv = keypoints(f.cams, c, X, 0.0, 1);
        points3d_t a = f.answer(h, encode(make_triplets("six", c[0], c[1], c[2], uv, 5)));
        ck_assert_int_eq(a.message_status, points3d_t::MESSAGE_OK);
        ck_assert_int_eq(a.num_points, (int)X.size());
        double worst = 0.0;
        for (size_t i = 0; i < X.size(); ++i) {
            ck_assert_msg(a.status[i] == points3d_t::STATUS_OK,
                          "triple %d%d%d point %zu: status %d", c[0], c[1], c[2], i, a.status[i]);
            worst = std::fmax(worst, dist3(a.xyz[i].data(), X[i]));
        }
        /* Float keypoints carry ~3e-5 px of rounding; through these cameras
         * (depth ~5, f ~470) that is ~3e-7 scene units, amplified a few
         * times by the geometry. */
        std::printf("noise-free, cameras %d %d %d: worst 3-D error %.3g\n", c[0], c[1], c[2],
                    worst);
        ck_assert_msg(worst <= 1e-5, "triple %d%d%d: worst 3-D error %g", c[0], c[1], c[2], worst);
    }
}
END_TEST

START_TEST(points_equal_the_core_batch_on_input_undistorted_by_opencv)
{
    Fixture f;
    optrid::Handler h(config(), &f.cache);
    auto X = scene_points(2000, 12);
    const int triples[][3] = {{1, 2, 4}, {2, 5, 1}, {0, 3, 2}};
    int n_checked = 0;
    for (const auto &c : triples) {
        auto uv = keypoints(f.cams, c, X, 0.7, 2);
        points3d_t a = f.answer(h, encode(make_triplets("six", c[0], c[1], c[2], uv, 9)));
        auto ref = oracle(f.cams, c, uv);
        ck_assert_int_eq(a.num_points, (int)uv.size());
        double worst = 0.0, worst_err = 0.0;
        for (size_t i = 0; i < uv.size(); ++i) {
            ck_assert_msg(a.status[i] == (int8_t)ref[i].status, "point %zu: status %d, oracle %d",
                          i, a.status[i], (int)ref[i].status);
            ck_assert_int_eq(a.point_id[i], 100 + (int64_t)i);
            if (ref[i].status < 0)
                continue;
            Eigen::Vector3d r(ref[i].X_world[0], ref[i].X_world[1], ref[i].X_world[2]);
            worst = std::fmax(worst, dist3(a.xyz[i].data(), r) / (1.0 + r.norm()));
            worst_err = std::fmax(worst_err, std::fabs((double)a.err_px2[i] - ref[i].err_px2) /
                                                 (1e-9 + ref[i].err_px2));
            n_checked++;
        }
        /* optrid stops undistorting at a forward error of 1e-8 px, the
         * oracle at 1e-13 px: the inputs differ by < 1e-8 px, which moves a
         * point by ~1e-10 of the scene; err_px2 is a float. */
        std::printf("cameras %d %d %d vs the oracle: worst relative 3-D difference %.3g, "
                    "err_px2 %.3g\n",
                    c[0], c[1], c[2], worst, worst_err);
        ck_assert_msg(worst <= 1e-9, "triple %d%d%d: worst relative 3-D difference %g", c[0], c[1],
                      c[2], worst);
        ck_assert_msg(worst_err <= 2e-6, "worst relative err_px2 difference %g", worst_err);
    }
    ck_assert_int_ge(n_checked, 5000);
}
END_TEST

START_TEST(the_linear_method_option_reaches_the_core)
{
    Fixture f;
    optrid::HandlerConfig cfg = config();
    cfg.options.method = OPTRI_METHOD_LINEAR;
    optrid::Handler h(cfg, &f.cache);
    auto X = scene_points(200, 13);
    const int c[3] = {0, 1, 4};
    auto uv = keypoints(f.cams, c, X, 1.0, 3);
    points3d_t a = f.answer(h, encode(make_triplets("six", 0, 1, 4, uv)));
    auto ref = oracle(f.cams, c, uv, OPTRI_METHOD_LINEAR);
    for (size_t i = 0; i < uv.size(); ++i) {
        Eigen::Vector3d r(ref[i].X_world[0], ref[i].X_world[1], ref[i].X_world[2]);
        ck_assert(dist3(a.xyz[i].data(), r) <= 1e-8 * (1.0 + r.norm()));
    }
}
END_TEST

START_TEST(nan_inf_and_uninvertible_keypoints_are_flagged_and_the_rest_unaffected)
{
    Fixture f;
    optrid::Handler h(config(), &f.cache);
    auto X = scene_points(40, 14);
    const int c[3] = {2, 1, 0};
    auto uv = keypoints(f.cams, c, X, 0.3, 4);
    auto clean = uv;
    uv[3][0] = kNaN;
    uv[7][5] = std::numeric_limits<double>::infinity();
    /* Far outside the image: beyond the strong lens's invertible region. */
    uv[11][0] = 60000.0;
    uv[11][1] = 50000.0;
    points3d_t a = f.answer(h, encode(make_triplets("six", 2, 1, 0, uv)));
    auto ref = oracle(f.cams, c, clean);
    ck_assert_int_eq(a.message_status, points3d_t::MESSAGE_OK);
    ck_assert_int_eq(a.status[3], points3d_t::STATUS_ERR_NONFINITE);
    ck_assert_int_eq(a.status[7], points3d_t::STATUS_ERR_NONFINITE);
    ck_assert_int_eq(a.status[11], points3d_t::STATUS_UNDISTORT_FAILED);
    for (size_t i : {3, 7, 11}) {
        ck_assert(std::isnan(a.xyz[i][0]) && std::isnan(a.xyz[i][1]) && std::isnan(a.xyz[i][2]));
        ck_assert(std::isnan(a.err_px2[i]));
    }
    for (size_t i = 0; i < uv.size(); ++i) {
        if (i == 3 || i == 7 || i == 11)
            continue;
        ck_assert_int_eq(a.status[i], (int8_t)ref[i].status);
        Eigen::Vector3d r(ref[i].X_world[0], ref[i].X_world[1], ref[i].X_world[2]);
        ck_assert(dist3(a.xyz[i].data(), r) <= 1e-8 * (1.0 + r.norm()));
    }
}
END_TEST

START_TEST(max_error_rejects_ok_points_above_it_and_still_sends_them)
{
    Fixture f;
    auto X = scene_points(500, 15);
    const int c[3] = {0, 1, 5};
    auto uv = keypoints(f.cams, c, X, 1.5, 5);
    auto ref = oracle(f.cams, c, uv);
    std::vector<double> errs;
    for (const auto &r : ref)
        errs.push_back(r.err_px2);
    std::sort(errs.begin(), errs.end());
    optrid::HandlerConfig cfg = config();
    /* Between two errors, so that rounding cannot put a point on the line. */
    cfg.max_error_px2 = 0.5 * (errs[250] + errs[251]);
    optrid::Handler h(cfg, &f.cache);
    optrid::Outcome o;
    points3d_t a = f.answer(h, encode(make_triplets("six", 0, 1, 5, uv)), &o);
    int rejected = 0;
    for (size_t i = 0; i < uv.size(); ++i) {
        const bool above = ref[i].err_px2 > cfg.max_error_px2;
        if (ref[i].status == OPTRI_OK && above) {
            ck_assert_int_eq(a.status[i], points3d_t::STATUS_REJECTED);
            ck_assert(std::isfinite(a.xyz[i][0]));
            rejected++;
        } else {
            ck_assert_int_eq(a.status[i], (int8_t)ref[i].status);
        }
    }
    ck_assert_int_ge(rejected, 200);
    ck_assert_int_eq(o.points_flagged, rejected + (int)std::count_if(ref.begin(), ref.end(),
                                                                     [](const optri_result_t &r) {
                                                                         return r.status > 0;
                                                                     }));
}
END_TEST

START_TEST(broken_messages_get_their_status_zero_points_and_a_reason)
{
    Fixture f;
    optrid::Handler h(config(10), &f.cache);
    auto uv = keypoints(f.cams, std::array<int, 3>{0, 1, 2}.data(), scene_points(4, 16), 0.0, 6);
    auto good = encode(make_triplets("six", 0, 1, 2, uv, 31));

    struct Case {
        const char *what;
        std::vector<uint8_t> bytes;
        int8_t status;
        bool header; /* utime, seq, rig and cameras echoed */
        int64_t version;
    };
    std::vector<Case> cases;
    std::mt19937 gen(7);
    std::vector<uint8_t> noise(300);
    for (auto &b : noise)
        b = (uint8_t)gen();
    cases.push_back({"random bytes", noise, points3d_t::MESSAGE_MALFORMED, false, -1});
    cases.push_back({"empty", {}, points3d_t::MESSAGE_MALFORMED, false, -1});
    cases.push_back({"truncated payload", std::vector<uint8_t>(good.begin(), good.end() - 5),
                     points3d_t::MESSAGE_MALFORMED, true, -1});
    cases.push_back({"truncated header", std::vector<uint8_t>(good.begin(), good.begin() + 30),
                     points3d_t::MESSAGE_MALFORMED, false, -1});
    auto lie = good;
    lie[8 + 8 + 8 + 4 + 3 + 1 + 3 + 3] = 5; /* num_points 4 -> 5 (low byte) */
    cases.push_back({"num_points lie", lie, points3d_t::MESSAGE_MALFORMED, true, -1});
    {
        std::vector<std::array<double, 6>> many(11, uv[0]);
        cases.push_back({"too many points", encode(make_triplets("six", 0, 1, 2, many, 32)),
                         points3d_t::MESSAGE_TOO_MANY_POINTS, true, -1});
    }
    cases.push_back({"unknown rig", encode(make_triplets("seven", 0, 1, 2, uv, 33)),
                     points3d_t::MESSAGE_UNKNOWN_RIG, true, -1});
    cases.push_back({"camera out of range", encode(make_triplets("six", 0, 6, 2, uv, 34)),
                     points3d_t::MESSAGE_BAD_CAMERA, true, 4});
    cases.push_back({"negative camera", encode(make_triplets("six", -1, 1, 2, uv, 35)),
                     points3d_t::MESSAGE_BAD_CAMERA, true, 4});
    cases.push_back({"repeated camera", encode(make_triplets("six", 2, 1, 2, uv, 36)),
                     points3d_t::MESSAGE_BAD_CAMERA, true, 4});
    {
        optri::points3d_t p;
        p.utime = p.seq = p.out_seq = p.calibration_version = 0;
        p.cameras[0] = p.cameras[1] = p.cameras[2] = 0;
        p.num_points = 0;
        p.message_status = 0;
        p.latency_us = 0;
        cases.push_back({"another type", encode(p), points3d_t::MESSAGE_MALFORMED, false, -1});
    }

    for (const Case &c : cases) {
        optrid::Outcome o;
        points3d_t a = f.answer(h, c.bytes, &o);
        ck_assert_msg(a.message_status == c.status, "%s: message_status %d, expected %d (%s)",
                      c.what, a.message_status, c.status, a.detail.c_str());
        ck_assert_msg(a.num_points == 0 && a.point_id.empty() && a.xyz.empty(),
                      "%s: points in a refused answer", c.what);
        ck_assert_msg(!a.detail.empty(), "%s: no reason", c.what);
        ck_assert_int_eq(a.out_seq, 17);
        ck_assert_msg(a.calibration_version == c.version, "%s: calibration_version %lld", c.what,
                      (long long)a.calibration_version);
        if (c.header) {
            ck_assert_msg(a.seq >= 31 && a.seq <= 36, "%s: seq %lld not echoed", c.what,
                          (long long)a.seq);
            ck_assert_msg(a.rig == "six" || a.rig == "seven", "%s: rig not echoed", c.what);
            ck_assert(a.utime == 1700000000000000 + a.seq);
        } else {
            ck_assert_msg(a.seq == 0 && a.utime == 0 && a.rig.empty() && a.cameras[0] == 0 &&
                              a.cameras[1] == 0 && a.cameras[2] == 0,
                          "%s: header fields not zero", c.what);
        }
        ck_assert_int_eq(o.message_status, c.status);
    }
}
END_TEST

START_TEST(an_empty_message_is_answered_ok_with_zero_points)
{
    Fixture f;
    optrid::Handler h(config(), &f.cache);
    points3d_t a = f.answer(h, encode(make_triplets("six", 3, 4, 5, {}, 8)));
    ck_assert_int_eq(a.message_status, points3d_t::MESSAGE_OK);
    ck_assert_int_eq(a.num_points, 0);
    ck_assert_int_eq(a.seq, 8);
    ck_assert_int_eq(a.calibration_version, 4);
    ck_assert(a.cameras[0] == 3 && a.cameras[1] == 4 && a.cameras[2] == 5);
}
END_TEST

START_TEST(chunks_on_threads_give_the_answer_of_one_call)
{
    Fixture f;
    optrid::Handler h(config(), &f.cache);
    auto X = scene_points(3001, 17);
    const int c[3] = {4, 2, 1};
    auto uv = keypoints(f.cams, c, X, 0.5, 7);
    auto bytes = encode(make_triplets("six", 4, 2, 1, uv));
    points3d_t whole = f.answer(h, bytes);

    /* Uneven chunks, on threads. */
    optrid::Outcome o;
    points3d_t parts =
        f.answer_in_chunks<points3d_t>(h, bytes, {0, 1, 257, 1000, 1001, 2500, 3001}, &o);
    ck_assert_int_eq(parts.num_points, whole.num_points);
    for (size_t i = 0; i < uv.size(); ++i) {
        ck_assert_int_eq(parts.status[i], whole.status[i]);
        ck_assert_int_eq(parts.point_id[i], whole.point_id[i]);
        for (int k = 0; k < 3; ++k)
            ck_assert(std::memcmp(&parts.xyz[i][(size_t)k], &whole.xyz[i][(size_t)k],
                                  sizeof(double)) == 0);
        ck_assert(std::memcmp(&parts.err_px2[i], &whole.err_px2[i], sizeof(float)) == 0);
    }
    ck_assert_int_eq(o.num_points, 3001);
    ck_assert_int_eq(o.points_ok + o.points_flagged + o.points_failed, 3001);
}
END_TEST

int main()
{
    Suite *s = suite_create("optrid handler");
    TCase *tc = optri_test::make_tcase("handler");
    tcase_add_test(tc, noise_free_keypoints_come_back_as_the_scene_points);
    tcase_add_test(tc, points_equal_the_core_batch_on_input_undistorted_by_opencv);
    tcase_add_test(tc, the_linear_method_option_reaches_the_core);
    tcase_add_test(tc, nan_inf_and_uninvertible_keypoints_are_flagged_and_the_rest_unaffected);
    tcase_add_test(tc, max_error_rejects_ok_points_above_it_and_still_sends_them);
    tcase_add_test(tc, broken_messages_get_their_status_zero_points_and_a_reason);
    tcase_add_test(tc, an_empty_message_is_answered_ok_with_zero_points);
    tcase_add_test(tc, chunks_on_threads_give_the_answer_of_one_call);
    suite_add_tcase(s, tc);
    return optri_test::run_suite(s);
}
