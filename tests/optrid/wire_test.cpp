/*
 * wire_test.cpp -- optrid's bounded reader against lcm-gen's C++ encoders
 * (an independent implementation of the wire format): every field read
 * back, and every way a message can be broken refused with a reason and
 * without allocating from the broken count (ASan and LeakSanitizer watch
 * this suite in build-san/).
 */
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

#include "messages.hpp"
#include "wire.hpp"

#include "check_util.h"

using optrid::HeaderState;
using optrid::ParseResult;
using optrid::TripletsView;
using namespace optrid_test;

namespace
{

std::vector<std::array<double, 6>> some_points(int n)
{
    std::vector<std::array<double, 6>> uv;
    for (int i = 0; i < n; ++i)
        uv.push_back({10.5 + i, 20.25 - i, 300.125, -4.0 * i, 1e-3 * i, 777.0});
    return uv;
}

ParseResult parse(const std::vector<uint8_t> &b, TripletsView *v, HeaderState *h,
                  std::string *detail, int64_t max_points = 1000)
{
    return optrid::parse_triplets(b.data(), b.size(), max_points, v, h, detail);
}

/* Big-endian int32 at byte offset `at`. */
void put_i32(std::vector<uint8_t> &b, size_t at, int32_t v)
{
    for (int i = 0; i < 4; ++i)
        b[at + (size_t)i] = (uint8_t)((uint32_t)v >> (24 - 8 * i));
}

/* Offset of num_points in an encoded keypoint_triplets_t with this rig. */
size_t num_points_offset(const std::string &rig)
{
    return 8 + 8 + 8 + 4 + rig.size() + 1 + 3;
}

/* Where `pattern` first occurs in b (b.size() if nowhere). */
size_t find_bytes(const std::vector<uint8_t> &b, const std::vector<uint8_t> &pattern)
{
    for (size_t at = 0; at + pattern.size() <= b.size(); ++at)
        if (std::memcmp(b.data() + at, pattern.data(), pattern.size()) == 0)
            return at;
    return b.size();
}

} // namespace

/* The sizes wire.hpp names, derived again from lcm-gen's encoders: the
 * growth of getEncodedSize() with one more point or camera, and where
 * fields land in an encoded status. */
START_TEST(layout_sizes_are_those_of_the_generated_encoders)
{
    namespace L = optrid::layout;
    const auto t0 = make_triplets("r", 0, 1, 2, some_points(0));
    const auto t1 = make_triplets("r", 0, 1, 2, some_points(1));
    ck_assert_int_eq(t1.getEncodedSize() - t0.getEncodedSize(), (int)L::kTripletPerPoint);
    ck_assert_int_eq(sizeof t1.point_id[0], (int)L::kTripletPointId);

    /* Tracks: one more point with two cameras, and one more camera (one
     * more int8 index, and its uv in the point). */
    const std::vector<std::array<double, 2>> two = {{1, 2}, {3, 4}};
    const std::vector<std::array<double, 2>> three = {{1, 2}, {3, 4}, {5, 6}};
    const auto k0 = make_tracks("r", {0, 1}, {}, {}, false);
    const auto k1 = make_tracks("r", {0, 1}, {two}, {3}, false);
    const auto k1c3 = make_tracks("r", {0, 1, 2}, {three}, {3}, false);
    ck_assert_int_eq(k1c3.getEncodedSize() - k1.getEncodedSize() - 1, (int)L::kTrackUvPerCamera);
    ck_assert_int_eq(k1.getEncodedSize() - k0.getEncodedSize(),
                     (int)(L::kTrackPointId + L::kTrackMask + 2 * L::kTrackUvPerCamera));
    ck_assert_int_eq(sizeof k1.point_id[0], (int)L::kTrackPointId);
    ck_assert_int_eq(sizeof k1.mask[0], (int)L::kTrackMask);

    optri::points3d_t p0{};
    p0.rig = "r";
    optri::points3d_t p1 = p0;
    p1.num_points = 1;
    p1.point_id = {1};
    p1.xyz = {{1.0, 2.0, 3.0}};
    p1.err_px2 = {0.5f};
    p1.status = {0};
    ck_assert_int_eq(p1.getEncodedSize() - p0.getEncodedSize(), (int)L::kPoints3dPerPoint);
    ck_assert_int_eq(sizeof p1.point_id[0], (int)L::kPoints3dPointId);
    ck_assert_int_eq(3 * sizeof p1.xyz[0][0], (int)L::kPoints3dXyz);
    ck_assert_int_eq(sizeof p1.err_px2[0], (int)L::kPoints3dErr);
    ck_assert_int_eq(sizeof p1.status[0], (int)L::kPoints3dStatus);

    /* A camera nests without its fingerprint: one more empty camera adds
     * the smallest camera_t. */
    optri::rig_calibration_t r0{};
    r0.rig = "r";
    optri::rig_calibration_t r1 = r0;
    r1.num_cameras = 1;
    r1.cameras.resize(1);
    r1.cameras[0] = optri::camera_t{};
    ck_assert_int_eq(r1.getEncodedSize() - r0.getEncodedSize(), (int)L::kMinCamera);

    /* daemon_status_t: uptime_us, exiting, the counters, interval_us, the
     * rates and gauges, num_channels and the first channel, found by
     * sentinel values. */
    optri::daemon_status_t st{};
    st.daemon = "d";
    st.uptime_us = 0x1111111111111111;
    st.interval_us = 0x2222222222222222;
    st.num_channels = 1;
    st.channel = {"ch@"};
    st.channel_received = {0};
    st.channel_gaps = {0};
    const auto b = encode(st);
    const size_t uptime = find_bytes(b, std::vector<uint8_t>(8, 0x11));
    const size_t interval = find_bytes(b, std::vector<uint8_t>(8, 0x22));
    const size_t channel = find_bytes(b, {'c', 'h', '@', 0});
    ck_assert(uptime < b.size() && interval < b.size() && channel < b.size());
    ck_assert_int_eq(interval - (uptime + 8 + 1), 8 * L::kStatusCounters);
    /* num_channels (4) and the string's length (4) come before its bytes. */
    ck_assert_int_eq(channel - 8 - (interval + 8), (int)L::kStatusIntervalToChannels);
    optrid::StatusSummary sum;
    std::string detail;
    ck_assert_msg(optrid::parse_status_summary(b.data(), b.size(), 8, &sum, &detail), "%s",
                  detail.c_str());
    ck_assert(sum.daemon == "d" && sum.interval_us == st.interval_us && !sum.exiting);
    ck_assert(sum.channels.size() == 1 && sum.channels[0] == "ch@");
}
END_TEST

START_TEST(triplets_fields_read_back_as_encoded)
{
    auto m = make_triplets("rig-A", 3, 0, 7, some_points(5), 42, 1000);
    auto b = encode(m);
    TripletsView v;
    HeaderState h;
    std::string detail;
    ck_assert_int_eq((int)parse(b, &v, &h, &detail), (int)ParseResult::ok);
    ck_assert(h == HeaderState::decoded);
    ck_assert_int_eq(v.utime, m.utime);
    ck_assert_int_eq(v.seq, 42);
    const std::string rig(v.rig); /* not a temporary inside the macro */
    ck_assert_str_eq(rig.c_str(), "rig-A");
    ck_assert_int_eq(v.cameras[0], 3);
    ck_assert_int_eq(v.cameras[1], 0);
    ck_assert_int_eq(v.cameras[2], 7);
    ck_assert_int_eq(v.num_points, 5);
    for (size_t i = 0; i < 5; ++i) {
        ck_assert_int_eq(v.point_id_at(i), 1000 + (int64_t)i);
        double x[3][2];
        v.uv_at(i, x);
        for (int k = 0; k < 3; ++k)
            for (int c = 0; c < 2; ++c)
                ck_assert_msg(x[k][c] == (double)m.uv[i][(size_t)k][(size_t)c],
                              "point %zu view %d coord %d: %g vs %g", i, k, c, x[k][c],
                              (double)m.uv[i][(size_t)k][(size_t)c]);
    }
}
END_TEST

START_TEST(empty_message_with_zero_points_is_valid)
{
    auto b = encode(make_triplets("r", 0, 1, 2, {}));
    TripletsView v;
    HeaderState h;
    std::string detail;
    ck_assert_int_eq((int)parse(b, &v, &h, &detail), (int)ParseResult::ok);
    ck_assert_int_eq(v.num_points, 0);
}
END_TEST

START_TEST(every_truncation_is_malformed)
{
    auto b = encode(make_triplets("house", 0, 1, 2, some_points(3)));
    for (size_t len = 0; len < b.size(); ++len) {
        std::vector<uint8_t> t(b.begin(), b.begin() + (long)len);
        TripletsView v;
        HeaderState h;
        std::string detail;
        ck_assert_msg(parse(t, &v, &h, &detail) == ParseResult::malformed,
                      "truncated to %zu of %zu bytes was not refused", len, b.size());
        ck_assert_msg(!detail.empty(), "no reason given at length %zu", len);
    }
}
END_TEST

START_TEST(trailing_bytes_are_malformed)
{
    auto b = encode(make_triplets("house", 0, 1, 2, some_points(3)));
    b.push_back(0);
    TripletsView v;
    HeaderState h;
    std::string detail;
    ck_assert(parse(b, &v, &h, &detail) == ParseResult::malformed);
    ck_assert(h == HeaderState::decoded); /* the header can still be echoed */
    ck_assert_msg(detail.find("num_points 3") != std::string::npos, "detail: %s", detail.c_str());
}
END_TEST

START_TEST(num_points_lies_are_malformed_or_too_many)
{
    const std::string rig = "house";
    auto good = encode(make_triplets(rig, 0, 1, 2, some_points(4)));
    const size_t at = num_points_offset(rig);
    const struct {
        int32_t n;
        ParseResult expect;
    } cases[] = {{3, ParseResult::malformed},
                 {5, ParseResult::malformed},
                 {-1, ParseResult::malformed},
                 {std::numeric_limits<int32_t>::min(), ParseResult::malformed},
                 /* Above --max-points: refused for that before anything is
                  * allocated or compared with the payload. */
                 {1001, ParseResult::too_many_points},
                 {std::numeric_limits<int32_t>::max(), ParseResult::too_many_points}};
    for (const auto &c : cases) {
        auto b = good;
        put_i32(b, at, c.n);
        TripletsView v;
        HeaderState h;
        std::string detail;
        ck_assert_msg(parse(b, &v, &h, &detail) == c.expect, "num_points %d: wrong verdict (%s)",
                      c.n, detail.c_str());
        ck_assert(h == HeaderState::decoded);
        ck_assert_int_eq(v.num_points, c.n);
    }
    /* A huge limit does not make a lie acceptable. */
    auto b = good;
    put_i32(b, at, 1 << 30);
    TripletsView v;
    HeaderState h;
    std::string detail;
    ck_assert(parse(b, &v, &h, &detail, std::numeric_limits<int32_t>::max()) ==
              ParseResult::malformed);
}
END_TEST

START_TEST(bad_strings_are_malformed)
{
    auto good = encode(make_triplets("abc", 0, 1, 2, some_points(1)));
    const size_t at = 8 + 8 + 8; /* the rig string's length */
    /* Length 0 (no terminator), negative, past the end, longer than the
     * rest of the message. */
    for (int32_t len : {0, -1, -2147483647 - 1, 2147483647, 1 << 20}) {
        auto b = good;
        put_i32(b, at, len);
        TripletsView v;
        HeaderState h;
        std::string detail;
        ck_assert_msg(parse(b, &v, &h, &detail) == ParseResult::malformed, "length %d accepted",
                      len);
        ck_assert(h == HeaderState::none);
    }
    /* No terminator where the length says it is. */
    auto b = good;
    b[at + 4 + 3] = 'x';
    TripletsView v;
    HeaderState h;
    std::string detail;
    ck_assert(parse(b, &v, &h, &detail) == ParseResult::malformed);
    ck_assert_msg(detail.find("terminator") != std::string::npos, "detail: %s", detail.c_str());
    /* An embedded NUL. */
    b = good;
    b[at + 4 + 1] = 0;
    ck_assert(parse(b, &v, &h, &detail) == ParseResult::malformed);
    ck_assert_msg(detail.find("NUL") != std::string::npos, "detail: %s", detail.c_str());
}
END_TEST

START_TEST(other_types_and_noise_are_malformed_with_the_type_named)
{
    optri::points3d_t p; /* lcm-gen's C++ types leave scalars uninitialised */
    p.utime = p.seq = p.out_seq = p.calibration_version = 0;
    p.cameras[0] = p.cameras[1] = p.cameras[2] = 0;
    p.num_points = 0;
    p.message_status = 0;
    p.latency_us = 0;
    auto b = encode(p);
    TripletsView v;
    HeaderState h;
    std::string detail;
    ck_assert(parse(b, &v, &h, &detail) == ParseResult::malformed);
    ck_assert_msg(detail.find("optri.points3d_t") != std::string::npos, "detail: %s",
                  detail.c_str());
    std::vector<uint8_t> noise = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
    ck_assert(parse(noise, &v, &h, &detail) == ParseResult::malformed);
    ck_assert_msg(detail.find("fingerprint") != std::string::npos, "detail: %s", detail.c_str());
    std::vector<uint8_t> tiny = {1, 2, 3};
    ck_assert(parse(tiny, &v, &h, &detail) == ParseResult::malformed);
    ck_assert(optrid::parse_triplets(nullptr, 0, 10, &v, &h, &detail) == ParseResult::malformed);
}
END_TEST

START_TEST(fingerprints_are_those_of_the_cpp_types)
{
    ck_assert(optrid::fingerprint_keypoint_triplets() == optri::keypoint_triplets_t::getHash());
    ck_assert(optrid::fingerprint_points3d() == optri::points3d_t::getHash());
    ck_assert(optrid::fingerprint_rig_calibration() == optri::rig_calibration_t::getHash());
    ck_assert(optrid::fingerprint_daemon_status() == optri::daemon_status_t::getHash());
    ck_assert(optrid::fingerprint_keypoint_tracks() == optri::keypoint_tracks_t::getHash());
    ck_assert(optrid::fingerprint_track_points() == optri::track_points_t::getHash());
}
END_TEST

START_TEST(rig_calibration_fields_read_back_as_encoded)
{
    auto cams = test_cameras();
    auto m = test_rig_message("rigX", cams, 77);
    auto b = encode(m);
    optrid::RigCalibrationFields f;
    std::string detail;
    ck_assert_msg(optrid::parse_rig_calibration(b.data(), b.size(), {128, 14}, &f, &detail),
                  "refused: %s", detail.c_str());
    ck_assert_str_eq(f.rig.c_str(), "rigX");
    ck_assert_int_eq(f.version, 77);
    ck_assert_int_eq((int)f.cameras.size(), (int)cams.size());
    for (size_t i = 0; i < cams.size(); ++i) {
        const auto &c = f.cameras[i];
        ck_assert_str_eq(c.name.c_str(), cams[i].name.c_str());
        ck_assert_int_eq(c.width, 1000);
        ck_assert_int_eq(c.height, 800);
        for (int r = 0; r < 3; ++r) {
            for (int k = 0; k < 3; ++k) {
                ck_assert(c.K[r][k] == cams[i].K(r, k));
                ck_assert(c.R[r][k] == cams[i].R(r, k));
            }
            ck_assert(c.t[r] == cams[i].t(r));
        }
        ck_assert(c.distortion == cams[i].D);
    }
}
END_TEST

START_TEST(rig_calibration_breakage_is_refused)
{
    auto m = test_rig_message("rigX", test_cameras(), 1);
    auto good = encode(m);
    std::string detail;
    optrid::RigCalibrationFields f;
    for (size_t len = 0; len < good.size(); len += 7) {
        ck_assert_msg(!optrid::parse_rig_calibration(good.data(), len, {128, 14}, &f, &detail),
                      "truncated to %zu accepted", len);
    }
    auto b = good;
    b.push_back(1);
    ck_assert(!optrid::parse_rig_calibration(b.data(), b.size(), {128, 14}, &f, &detail));
    /* num_cameras: negative, above the limit, and more than the bytes hold. */
    const size_t at = 8 + 8 + 4 + 4 + 1 + 8; /* fingerprint utime rig version */
    for (int32_t n : {-1, 129, 100, std::numeric_limits<int32_t>::max()}) {
        b = good;
        put_i32(b, at, n);
        ck_assert_msg(!optrid::parse_rig_calibration(b.data(), b.size(), {128, 14}, &f, &detail),
                      "num_cameras %d accepted", n);
        ck_assert_msg(detail.find("num_cameras") != std::string::npos, "detail: %s",
                      detail.c_str());
    }
    /* num_distortion above OpenCV's 14. */
    m.cameras[0].num_distortion = 15;
    m.cameras[0].distortion.assign(15, 0.0);
    b = encode(m);
    ck_assert(!optrid::parse_rig_calibration(b.data(), b.size(), {128, 14}, &f, &detail));
    ck_assert_msg(detail.find("num_distortion") != std::string::npos, "detail: %s", detail.c_str());
}
END_TEST

START_TEST(answers_read_back_as_encoded_and_breakage_is_refused)
{
    optri::points3d_t p;
    p.utime = 7;
    p.seq = 8;
    p.rig = "rig";
    p.cameras[0] = 1;
    p.cameras[1] = 2;
    p.cameras[2] = 3;
    p.out_seq = 9;
    p.calibration_version = 10;
    p.num_points = 3;
    p.point_id = {5, -6, 7};
    p.xyz = {{1.0, 2.0, 3.0}, {-4.5, 5.5, 1e300}, {NAN, 0.0, -0.0}};
    p.err_px2 = {0.25f, 1e-30f, NAN};
    p.status = {0, 100, -3};
    p.message_status = 0;
    p.latency_us = 1234;
    p.detail = "d";
    auto b = encode(p);
    optrid::Points3dView v;
    std::string detail;
    ck_assert_msg(optrid::parse_points3d(b.data(), b.size(), &v, &detail), "%s", detail.c_str());
    ck_assert(v.utime == 7 && v.seq == 8 && v.out_seq == 9 && v.calibration_version == 10);
    ck_assert(v.cameras[0] == 1 && v.cameras[1] == 2 && v.cameras[2] == 3);
    ck_assert_int_eq(v.num_points, 3);
    ck_assert_int_eq(v.latency_us, 1234);
    ck_assert(std::string(v.rig) == "rig" && std::string(v.detail) == "d");
    for (size_t i = 0; i < 3; ++i) {
        ck_assert_int_eq(v.point_id_at(i), p.point_id[i]);
        ck_assert_int_eq(v.status[i], p.status[i]);
        double X[3];
        v.xyz_at(i, X);
        ck_assert(std::memcmp(X, p.xyz[i].data(), sizeof X) == 0);
        float e = v.err_px2_at(i);
        ck_assert(std::memcmp(&e, &p.err_px2[i], sizeof e) == 0);
    }
    for (size_t len = 0; len < b.size(); ++len)
        ck_assert_msg(!optrid::parse_points3d(b.data(), len, &v, &detail),
                      "truncated to %zu accepted", len);
    b.push_back(0);
    ck_assert(!optrid::parse_points3d(b.data(), b.size(), &v, &detail));
}
END_TEST

int main()
{
    Suite *s = suite_create("optrid wire");
    TCase *tc = optri_test::make_tcase("wire");
    tcase_add_test(tc, triplets_fields_read_back_as_encoded);
    tcase_add_test(tc, empty_message_with_zero_points_is_valid);
    tcase_add_test(tc, every_truncation_is_malformed);
    tcase_add_test(tc, trailing_bytes_are_malformed);
    tcase_add_test(tc, num_points_lies_are_malformed_or_too_many);
    tcase_add_test(tc, bad_strings_are_malformed);
    tcase_add_test(tc, other_types_and_noise_are_malformed_with_the_type_named);
    tcase_add_test(tc, fingerprints_are_those_of_the_cpp_types);
    tcase_add_test(tc, layout_sizes_are_those_of_the_generated_encoders);
    tcase_add_test(tc, rig_calibration_fields_read_back_as_encoded);
    tcase_add_test(tc, rig_calibration_breakage_is_refused);
    tcase_add_test(tc, answers_read_back_as_encoded_and_breakage_is_refused);
    suite_add_tcase(s, tc);
    return optri_test::run_suite(s);
}
