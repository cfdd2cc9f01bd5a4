/*
 * tracks_test.cpp -- optri.keypoint_tracks_t in, optri.track_points_t out:
 * the reader against lcm-gen's C++ encoder, and the handler against
 * independent oracles, as handler_test.cpp does for triplets:
 *   - noise-free tracks over 2 .. 6 cameras with random masks come back as
 *     the scene points, each with the cameras it was seen in;
 *   - noisy tracks equal the core's lean batch (with the mask) on keypoints
 *     undistorted by OpenCV run to convergence, through projection
 *     matrices built here with Eigen -- points, errors, statuses, views,
 *     and the covariance with its estimated sigma;
 *   - a view a point lacks is never read (garbage there changes nothing);
 *   - bad masks are per-point errors, bad headers message-level ones with
 *     the header echoed exactly when it could be decoded.
 */
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "calibration.hpp"
#include "camera.h"
#include "handler.hpp"
#include "handler_fixture.hpp"
#include "messages.hpp"
#include "optri/optri.h"
#include "random.h"
#include "wire.hpp"

#include "check_util.h"

using namespace optrid_test;
using optri::points3d_t;
using optri::track_points_t;

namespace
{

const double kNaN = std::numeric_limits<double>::quiet_NaN();

using Track = std::vector<std::array<double, 2>>;

struct Fixture : HandlerFixture {
    track_points_t answer(const optrid::Handler &h, const std::vector<uint8_t> &bytes,
                          optrid::Outcome *o = nullptr)
    {
        return answer_as<track_points_t>(h, bytes, o);
    }
};

/* Random masks over n cameras with at least two bits; every fourth full. */
std::vector<uint32_t> masks(size_t count, int n, uint64_t seed)
{
    optri_test::Rng rng(seed);
    std::vector<uint32_t> m(count);
    const uint32_t full = (1u << n) - 1u;
    for (size_t i = 0; i < count; ++i) {
        if (i % 4 == 0) {
            m[i] = full;
            continue;
        }
        uint32_t b;
        do
            b = (uint32_t)(rng.uniform(0.0, 1.0) * (double)(full + 1)) & full;
        while (__builtin_popcount(b) < 2);
        m[i] = b;
    }
    return m;
}

/* Raw keypoints of the scene points in cameras c, plus noise of sigma px;
 * views a mask lacks get far-away garbage (never to be read). */
std::vector<Track> tracks(const std::vector<TestCamera> &cams, const std::vector<int> &c,
                          const std::vector<Eigen::Vector3d> &X, const std::vector<uint32_t> &m,
                          double sigma, uint64_t seed)
{
    optri_test::Rng rng(seed);
    std::vector<Track> uv;
    for (size_t i = 0; i < X.size(); ++i) {
        Track t(c.size());
        for (size_t k = 0; k < c.size(); ++k) {
            if (!(m[i] >> k & 1u)) {
                t[k] = {60000.0 + (double)k, -50000.0};
                continue;
            }
            Eigen::Vector2d r = raw_pixel(cams[(size_t)c[k]], X[i]);
            t[k] = {r(0) + sigma * rng.normal(), r(1) + sigma * rng.normal()};
        }
        uv.push_back(t);
    }
    return uv;
}

struct Reference {
    std::vector<double> X, err, cov, sigma;
    std::vector<optri_status_t> status;
    std::vector<uint32_t> views;
};

/* The oracle: float keypoints (as sent), the observed ones undistorted by
 * OpenCV to convergence -> the core's lean batch with the mask, through
 * Eigen-built P matrices. */
Reference oracle(const std::vector<TestCamera> &cams, const std::vector<int> &c,
                 const std::vector<Track> &uv, const std::vector<uint32_t> &m)
{
    const size_t n = uv.size(), nc = c.size();
    std::vector<double> x(n * nc * 2, kNaN);
    for (size_t k = 0; k < nc; ++k) {
        std::vector<Eigen::Vector2d> raw;
        std::vector<size_t> who;
        for (size_t i = 0; i < n; ++i)
            if (m[i] >> k & 1u) {
                raw.emplace_back((double)(float)uv[i][k][0], (double)(float)uv[i][k][1]);
                who.push_back(i);
            }
        std::vector<Eigen::Vector2d> und = undistort_to_convergence(cams[(size_t)c[k]], raw);
        for (size_t j = 0; j < who.size(); ++j) {
            x[(who[j] * nc + k) * 2] = und[j](0);
            x[(who[j] * nc + k) * 2 + 1] = und[j](1);
        }
    }
    double Pa[16][3][4];
    for (size_t k = 0; k < nc; ++k)
        optri_test::to_array(cams[(size_t)c[k]].P(), Pa[k]);
    optri_rig_t rig;
    optri_rig_init(&rig, (int)nc, (const double(*)[3][4])Pa, OPTRI_DEFAULT_F0);
    optri_options_t opt = optri_options_default();
    Reference r;
    r.X.resize(n * 3), r.err.resize(n), r.cov.resize(n * 9), r.sigma.resize(n);
    r.status.resize(n), r.views.resize(n);
    optri_points_out_t out = {};
    out.X_world = reinterpret_cast<double(*)[3]>(r.X.data());
    out.err_px2 = r.err.data();
    out.status = r.status.data();
    out.views = r.views.data();
    out.covariance = reinterpret_cast<double(*)[3][3]>(r.cov.data());
    out.sigma_px = r.sigma.data();
    ck_assert_int_eq(optri_rig_triangulate_points(&rig, &opt, n,
                                                  reinterpret_cast<const double(*)[2]>(x.data()),
                                                  m.data(), &out),
                     OPTRI_OK);
    return r;
}

optrid::HandlerConfig config(int64_t max_points = 100000)
{
    optrid::HandlerConfig c;
    c.max_points = max_points;
    return c;
}

double dist3(const double *a, const double *b)
{
    return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                     (a[2] - b[2]) * (a[2] - b[2]));
}

const std::vector<std::vector<int>> kCameraSets = {
    {0, 1}, {4, 2}, {1, 2, 4}, {5, 3, 0, 2}, {0, 1, 2, 3, 4}, {5, 4, 3, 2, 1, 0}};

} // namespace

START_TEST(the_reader_takes_what_lcm_gen_writes)
{
    std::vector<Track> uv = {{{{1.5, 2.5}}, {{3.5, 4.5}}, {{5.5, 6.5}}, {{7.5, 8.5}}},
                             {{{9.5, 10.5}}, {{11.5, 12.5}}, {{13.5, 14.5}}, {{15.5, 16.5}}}};
    auto msg = make_tracks("rig a", {3, 0, 7, 2}, uv, {0x5u, 0xfu}, true, 42, 1000);
    auto b = encode(msg);
    optrid::TracksView v;
    optrid::HeaderState h;
    std::string detail;
    ck_assert(optrid::parse_tracks(b.data(), b.size(), 10, 16, &v, &h, &detail) ==
              optrid::ParseResult::ok);
    ck_assert(h == optrid::HeaderState::decoded);
    ck_assert_int_eq(v.seq, 42);
    ck_assert(v.utime == 1700000000000042);
    ck_assert(v.rig == "rig a");
    ck_assert_int_eq(v.num_cameras, 4);
    ck_assert(v.cameras[0] == 3 && v.cameras[1] == 0 && v.cameras[2] == 7 && v.cameras[3] == 2);
    ck_assert_int_eq(v.covariance, 1);
    ck_assert_int_eq(v.num_points, 2);
    for (size_t i = 0; i < 2; ++i) {
        ck_assert_int_eq(v.point_id_at(i), 1000 + (int64_t)i);
        double x[16][2];
        v.uv_at(i, x);
        for (size_t k = 0; k < 4; ++k)
            ck_assert(x[k][0] == uv[i][k][0] && x[k][1] == uv[i][k][1]);
    }
    ck_assert_uint_eq(v.mask_at(0), 0x5u);
    ck_assert_uint_eq(v.mask_at(1), 0xfu);

    /* Every byte is accounted for: one more or one fewer is malformed. */
    auto longer = b;
    longer.push_back(0);
    ck_assert(optrid::parse_tracks(longer.data(), longer.size(), 10, 16, &v, &h, &detail) ==
              optrid::ParseResult::malformed);
    ck_assert(optrid::parse_tracks(b.data(), b.size() - 1, 10, 16, &v, &h, &detail) ==
              optrid::ParseResult::malformed);
    ck_assert(h == optrid::HeaderState::decoded);
    /* max_points before the arrays; the camera limit of the caller. */
    ck_assert(optrid::parse_tracks(b.data(), b.size(), 1, 16, &v, &h, &detail) ==
              optrid::ParseResult::too_many_points);
    ck_assert(optrid::parse_tracks(b.data(), b.size(), 10, 3, &v, &h, &detail) ==
              optrid::ParseResult::malformed);
    ck_assert_msg(detail.find("num_cameras is 4 (2 .. 3)") != std::string::npos, "%s",
                  detail.c_str());
    /* A triplets message is not a tracks message. */
    auto t = encode(make_triplets("six", 0, 1, 2, {}));
    ck_assert(optrid::parse_tracks(t.data(), t.size(), 10, 16, &v, &h, &detail) ==
              optrid::ParseResult::malformed);
    ck_assert(h == optrid::HeaderState::none);
    ck_assert_msg(detail.find("optri.keypoint_triplets_t") != std::string::npos, "%s",
                  detail.c_str());
}
END_TEST

START_TEST(noise_free_tracks_come_back_as_the_scene_points_with_their_cameras)
{
    Fixture f;
    optrid::Handler h(config(), &f.cache);
    auto X = scene_points(300, 21);
    for (const auto &c : kCameraSets) {
        auto m = masks(X.size(), (int)c.size(), 100 + c.size());
        auto uv = tracks(f.cams, c, X, m, 0.0, 1);
        track_points_t a = f.answer(h, encode(make_tracks("six", c, uv, m, false, 5)));
        ck_assert_int_eq(a.message_status, points3d_t::MESSAGE_OK);
        ck_assert_int_eq(a.num_points, (int)X.size());
        ck_assert_int_eq(a.num_cameras, (int)c.size());
        for (size_t k = 0; k < c.size(); ++k)
            ck_assert_int_eq(a.cameras[k], c[k]);
        ck_assert_int_eq(a.num_covariance, 0);
        ck_assert_int_eq(a.calibration_version, 4);
        double worst = 0.0;
        for (size_t i = 0; i < X.size(); ++i) {
            ck_assert_msg(a.status[i] == points3d_t::STATUS_OK, "%zu cameras, point %zu: status %d",
                          c.size(), i, a.status[i]);
            ck_assert_int_eq((uint32_t)a.views[i], m[i]);
            worst = std::fmax(worst, dist3(a.xyz[i].data(), X[i].data()));
        }
        std::printf("noise-free tracks, %zu cameras: worst 3-D error %.3g\n", c.size(), worst);
        ck_assert_msg(worst <= 1e-5, "%zu cameras: worst 3-D error %g", c.size(), worst);
    }
}
END_TEST

START_TEST(tracks_equal_the_core_lean_batch_with_the_mask_on_input_undistorted_by_opencv)
{
    Fixture f;
    optrid::Handler h(config(), &f.cache);
    auto X = scene_points(1500, 22);
    int n_checked = 0;
    for (const auto &c : kCameraSets) {
        auto m = masks(X.size(), (int)c.size(), 200 + c.size());
        auto uv = tracks(f.cams, c, X, m, 0.7, 2);
        for (bool cov : {false, true}) {
            track_points_t a = f.answer(h, encode(make_tracks("six", c, uv, m, cov, 9)));
            Reference ref = oracle(f.cams, c, uv, m);
            ck_assert_int_eq(a.message_status, points3d_t::MESSAGE_OK);
            ck_assert_int_eq(a.num_points, (int)X.size());
            ck_assert_int_eq(a.num_covariance, cov ? (int)X.size() : 0);
            double worst = 0.0, worst_err = 0.0, worst_cov = 0.0, worst_sigma = 0.0;
            for (size_t i = 0; i < X.size(); ++i) {
                ck_assert_msg(a.status[i] == (int8_t)ref.status[i],
                              "point %zu: status %d, oracle %d", i, a.status[i],
                              (int)ref.status[i]);
                ck_assert_int_eq(a.point_id[i], 100 + (int64_t)i);
                if (ref.status[i] < 0)
                    continue;
                ck_assert_int_eq((uint32_t)a.views[i], ref.views[i]);
                const double *r = &ref.X[i * 3];
                const double rn = std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
                worst = std::fmax(worst, dist3(a.xyz[i].data(), r) / (1.0 + rn));
                /* Relative, but a residual r px moves by ~2 r 1e-8 px^2:
                 * near zero (two views) the floor 1e-4 px^2 takes over. */
                worst_err = std::fmax(worst_err, std::fabs((double)a.err_px2[i] - ref.err[i]) /
                                                     (1e-4 + ref.err[i]));
                if (cov) {
                    static const int rr[6] = {0, 0, 0, 1, 1, 2}, cc[6] = {0, 1, 2, 1, 2, 2};
                    /* The covariance is sigma^2 times a shape: the shapes
                     * compare relatively, sigma as err_px2 does. */
                    const double *V = &ref.cov[i * 9];
                    const double s2 = ref.sigma[i] * ref.sigma[i];
                    const double sa2 = (double)a.sigma_px[i] * (double)a.sigma_px[i];
                    const double scale = (std::fabs(V[0]) + std::fabs(V[4]) + std::fabs(V[8])) / s2;
                    for (int q = 0; q < 6; ++q)
                        worst_cov = std::fmax(worst_cov,
                                              std::fabs((double)a.covariance[i][(size_t)q] / sa2 -
                                                        V[3 * rr[q] + cc[q]] / s2) /
                                                  scale);
                    const double s_ref =
                        std::sqrt(ref.err[i] / (2.0 * __builtin_popcount(m[i]) - 3.0));
                    ck_assert(std::fabs(ref.sigma[i] - s_ref) <= 1e-12 * (1.0 + s_ref));
                    worst_sigma =
                        std::fmax(worst_sigma, std::fabs((double)a.sigma_px[i] - ref.sigma[i]) /
                                                   (1e-2 + ref.sigma[i]));
                }
                n_checked++;
            }
            /* As in handler_test: the inputs differ by < 1e-8 px; err_px2,
             * the covariance and sigma are floats. */
            std::printf("%zu cameras%s vs the oracle: worst relative 3-D difference %.3g, "
                        "err_px2 %.3g, covariance %.3g, sigma %.3g\n",
                        c.size(), cov ? " with covariance" : "", worst, worst_err, worst_cov,
                        worst_sigma);
            ck_assert_msg(worst <= 1e-9, "worst relative 3-D difference %g", worst);
            ck_assert_msg(worst_err <= 2e-6, "worst relative err_px2 difference %g", worst_err);
            ck_assert_msg(worst_cov <= 2e-6, "worst relative covariance difference %g", worst_cov);
            ck_assert_msg(worst_sigma <= 2e-6, "worst relative sigma difference %g", worst_sigma);
        }
    }
    ck_assert_int_ge(n_checked, 15000);
}
END_TEST

START_TEST(bad_masks_and_keypoints_are_per_point_errors_and_the_rest_unaffected)
{
    Fixture f;
    optrid::Handler h(config(), &f.cache);
    const std::vector<int> c = {2, 1, 0, 4};
    auto X = scene_points(40, 23);
    auto m = masks(X.size(), 4, 300);
    auto uv = tracks(f.cams, c, X, m, 0.3, 4);
    auto clean_m = m;
    auto clean_uv = uv;
    m[3] = 0x1u;  /* one camera */
    m[5] = 0u;    /* none */
    m[7] = 0x13u; /* bit 4 of a 4-camera message */
    m[9] = 0xffffffffu;
    m[11] = 0xfu;
    uv[11][2] = {kNaN, 5.0}; /* observed NaN */
    m[13] = 0xfu;
    uv[13][0] = {60000.0, 50000.0}; /* observed, beyond the strong lens */
    /* Garbage where the mask says unseen: point 15 lacks camera 1 (index
     * 1 of the message) and has NaN and Inf there. */
    m[15] = clean_m[15] = 0xdu;
    uv[15][1] = {kNaN, std::numeric_limits<double>::infinity()};
    track_points_t a = f.answer(h, encode(make_tracks("six", c, uv, m, true, 3)));
    Reference ref = oracle(f.cams, c, clean_uv, clean_m);
    ck_assert_int_eq(a.message_status, points3d_t::MESSAGE_OK);
    for (size_t i : {3, 5, 7, 9})
        ck_assert_msg(a.status[i] == points3d_t::STATUS_ERR_SIZE, "point %zu: status %d", i,
                      a.status[i]);
    ck_assert_int_eq(a.status[11], points3d_t::STATUS_ERR_NONFINITE);
    ck_assert_int_eq(a.status[13], points3d_t::STATUS_UNDISTORT_FAILED);
    for (size_t i : {3, 5, 7, 9, 11, 13}) {
        ck_assert(std::isnan(a.xyz[i][0]) && std::isnan(a.xyz[i][1]) && std::isnan(a.xyz[i][2]));
        ck_assert(std::isnan(a.err_px2[i]) && std::isnan(a.sigma_px[i]));
        for (int q = 0; q < 6; ++q)
            ck_assert(std::isnan(a.covariance[i][(size_t)q]));
    }
    for (size_t i = 0; i < X.size(); ++i) {
        if (i == 3 || i == 5 || i == 7 || i == 9 || i == 11 || i == 13)
            continue;
        ck_assert_int_eq(a.status[i], (int8_t)ref.status[i]);
        ck_assert_int_eq((uint32_t)a.views[i], clean_m[i]);
        const double *r = &ref.X[i * 3];
        ck_assert(dist3(a.xyz[i].data(), r) <= 1e-8 * (1.0 + std::fabs(r[2])));
    }
}
END_TEST

START_TEST(broken_tracks_messages_get_their_status_zero_points_and_a_reason)
{
    Fixture f;
    optrid::Handler h(config(10), &f.cache);
    const std::vector<int> c = {0, 1, 2, 3};
    auto X = scene_points(4, 24);
    auto m = masks(X.size(), 4, 400);
    auto uv = tracks(f.cams, c, X, m, 0.0, 6);
    auto good = encode(make_tracks("six", c, uv, m, false, 31));

    struct Case {
        const char *what;
        std::vector<uint8_t> bytes;
        int8_t status;
        bool header;
        int64_t version;
    };
    std::vector<Case> cases;
    cases.push_back({"truncated payload", std::vector<uint8_t>(good.begin(), good.end() - 5),
                     points3d_t::MESSAGE_MALFORMED, true, -1});
    cases.push_back({"truncated header", std::vector<uint8_t>(good.begin(), good.begin() + 30),
                     points3d_t::MESSAGE_MALFORMED, false, -1});
    {
        std::vector<Track> many(11, uv[0]);
        std::vector<uint32_t> mm(11, m[0]);
        cases.push_back({"too many points", encode(make_tracks("six", c, many, mm, false, 32)),
                         points3d_t::MESSAGE_TOO_MANY_POINTS, true, -1});
    }
    cases.push_back({"unknown rig", encode(make_tracks("seven", c, uv, m, false, 33)),
                     points3d_t::MESSAGE_UNKNOWN_RIG, true, -1});
    cases.push_back({"camera out of range",
                     encode(make_tracks("six", {0, 1, 6, 2}, uv, m, false, 34)),
                     points3d_t::MESSAGE_BAD_CAMERA, true, 4});
    cases.push_back({"negative camera", encode(make_tracks("six", {0, 1, 2, -1}, uv, m, false, 35)),
                     points3d_t::MESSAGE_BAD_CAMERA, true, 4});
    cases.push_back({"repeated camera", encode(make_tracks("six", {3, 1, 2, 3}, uv, m, false, 36)),
                     points3d_t::MESSAGE_BAD_CAMERA, true, 4});
    /* covariance is a flag: anything but 0 and 1 is a broken message, not
     * a yes (the header is decoded, so the fields before it are echoed). */
    for (int8_t flag : {(int8_t)7, (int8_t)-1}) {
        auto bad = make_tracks("six", c, uv, m, false, 35);
        bad.covariance = flag;
        cases.push_back({flag == 7 ? "covariance 7" : "covariance -1", encode(bad),
                         points3d_t::MESSAGE_MALFORMED, true, -1});
    }
    {
        /* One camera, and seventeen: the fields before the cameras are
         * echoed, the cameras are not. */
        std::vector<Track> one(X.size(), Track(1, {{1.0, 2.0}}));
        cases.push_back({"one camera", encode(make_tracks("six", {0}, one, m, false, 31)),
                         points3d_t::MESSAGE_MALFORMED, true, -1});
        std::vector<int> seventeen(17, 0);
        std::vector<Track> many(X.size(), Track(17, {{1.0, 2.0}}));
        cases.push_back({"seventeen cameras",
                         encode(make_tracks("six", seventeen, many, m, false, 32)),
                         points3d_t::MESSAGE_MALFORMED, true, -1});
    }

    for (const Case &cs : cases) {
        optrid::Outcome o;
        track_points_t a = f.answer(h, cs.bytes, &o);
        ck_assert_msg(a.message_status == cs.status, "%s: message_status %d, expected %d (%s)",
                      cs.what, a.message_status, cs.status, a.detail.c_str());
        ck_assert_msg(a.num_points == 0 && a.point_id.empty() && a.xyz.empty() &&
                          a.num_covariance == 0,
                      "%s: points in a refused answer", cs.what);
        ck_assert_msg(!a.detail.empty(), "%s: no reason", cs.what);
        std::printf("%s: %s\n", cs.what, a.detail.c_str());
        ck_assert_int_eq(a.out_seq, 17);
        ck_assert_msg(a.calibration_version == cs.version, "%s: calibration_version %lld", cs.what,
                      (long long)a.calibration_version);
        if (cs.header) {
            ck_assert_msg(a.seq >= 31 && a.seq <= 36, "%s: seq %lld not echoed", cs.what,
                          (long long)a.seq);
            ck_assert(a.utime == 1700000000000000 + a.seq);
            ck_assert_msg(a.rig == "six" || a.rig == "seven", "%s: rig not echoed", cs.what);
        } else {
            ck_assert_msg(a.seq == 0 && a.utime == 0 && a.rig.empty() && a.num_cameras == 0,
                          "%s: header fields not zero", cs.what);
        }
        ck_assert_int_eq(o.message_status, cs.status);
        if (std::strncmp(cs.what, "covariance", 10) == 0)
            ck_assert_msg(a.detail.find("covariance is " + std::string(cs.what + 11) +
                                        " (0 or 1)") != std::string::npos,
                          "%s: detail %s", cs.what, a.detail.c_str());
    }
}
END_TEST

START_TEST(chunks_of_a_tracks_message_on_threads_give_the_answer_of_one_call)
{
    Fixture f;
    optrid::Handler h(config(), &f.cache);
    const std::vector<int> c = {4, 2, 1, 5, 0};
    auto X = scene_points(3001, 25);
    auto m = masks(X.size(), 5, 500);
    auto uv = tracks(f.cams, c, X, m, 0.5, 7);
    auto bytes = encode(make_tracks("six", c, uv, m, true));
    track_points_t whole = f.answer(h, bytes);

    /* Uneven chunks, on threads. */
    optrid::Outcome o;
    track_points_t parts =
        f.answer_in_chunks<track_points_t>(h, bytes, {0, 1, 257, 1000, 1001, 2500, 3001}, &o);
    ck_assert_int_eq(parts.num_points, whole.num_points);
    ck_assert_int_eq(parts.num_covariance, whole.num_covariance);
    for (size_t i = 0; i < uv.size(); ++i) {
        ck_assert_int_eq(parts.status[i], whole.status[i]);
        ck_assert_int_eq(parts.views[i], whole.views[i]);
        ck_assert(std::memcmp(parts.xyz[i].data(), whole.xyz[i].data(), 3 * sizeof(double)) == 0);
        ck_assert(std::memcmp(&parts.err_px2[i], &whole.err_px2[i], sizeof(float)) == 0);
        ck_assert(std::memcmp(parts.covariance[i].data(), whole.covariance[i].data(),
                              6 * sizeof(float)) == 0);
    }
    ck_assert_int_eq(o.num_points, 3001);
    ck_assert_int_eq(o.points_ok + o.points_flagged + o.points_failed, 3001);
}
END_TEST

START_TEST(triplets_are_still_answered_with_points3d_t_beside_tracks)
{
    Fixture f;
    optrid::Handler h(config(), &f.cache);
    auto X = scene_points(50, 26);
    const std::vector<int> c = {0, 1, 2};
    std::vector<uint32_t> full(X.size(), 0x7u);
    auto uv = tracks(f.cams, c, X, full, 0.4, 8);
    std::vector<std::array<double, 6>> uv6;
    for (const auto &t : uv)
        uv6.push_back({t[0][0], t[0][1], t[1][0], t[1][1], t[2][0], t[2][1]});
    track_points_t a = f.answer(h, encode(make_tracks("six", c, uv, full, false)));
    std::vector<uint8_t> out;
    optrid::Outcome o;
    auto tb = encode(make_triplets("six", 0, 1, 2, uv6));
    optrid::Request req{tb.data(), tb.size(), optrid::now_utime(), f.cal};
    h.handle(req, 18, &out, &o);
    points3d_t p;
    ck_assert(decode(out, &p));
    ck_assert_int_eq(p.num_points, a.num_points);
    /* Full three-camera tracks are the triplets: the same points. */
    for (size_t i = 0; i < X.size(); ++i) {
        ck_assert_int_eq(p.status[i], a.status[i]);
        ck_assert(dist3(p.xyz[i].data(), a.xyz[i].data()) <= 1e-12 * (1.0 + X[i].norm()));
    }
}
END_TEST

int main()
{
    Suite *s = suite_create("optrid tracks");
    TCase *tc = optri_test::make_tcase("tracks");
    tcase_add_test(tc, the_reader_takes_what_lcm_gen_writes);
    tcase_add_test(tc, noise_free_tracks_come_back_as_the_scene_points_with_their_cameras);
    tcase_add_test(tc,
                   tracks_equal_the_core_lean_batch_with_the_mask_on_input_undistorted_by_opencv);
    tcase_add_test(tc, bad_masks_and_keypoints_are_per_point_errors_and_the_rest_unaffected);
    tcase_add_test(tc, broken_tracks_messages_get_their_status_zero_points_and_a_reason);
    tcase_add_test(tc, chunks_of_a_tracks_message_on_threads_give_the_answer_of_one_call);
    tcase_add_test(tc, triplets_are_still_answered_with_points3d_t_beside_tracks);
    suite_add_tcase(s, tc);
    return optri_test::run_suite(s);
}
