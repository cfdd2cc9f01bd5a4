/*
 * wire.cpp -- bounded reads of LCM encodings (see wire.hpp for why).
 */
#include "wire.hpp"

#include <cstdio>
#include <cstring>

/* The C++ types, for their public getHash() only: decoding is done here. */
#include "optri/daemon_status_t.hpp"
#include "optri/keypoint_tracks_t.hpp"
#include "optri/keypoint_triplets_t.hpp"
#include "optri/points3d_t.hpp"
#include "optri/rig_calibration_t.hpp"
#include "optri/track_points_t.hpp"

namespace optrid
{

int64_t fingerprint_keypoint_triplets()
{
    return optri::keypoint_triplets_t::getHash();
}
int64_t fingerprint_points3d()
{
    return optri::points3d_t::getHash();
}
int64_t fingerprint_rig_calibration()
{
    return optri::rig_calibration_t::getHash();
}
int64_t fingerprint_daemon_status()
{
    return optri::daemon_status_t::getHash();
}
int64_t fingerprint_keypoint_tracks()
{
    return optri::keypoint_tracks_t::getHash();
}
int64_t fingerprint_track_points()
{
    return optri::track_points_t::getHash();
}

namespace
{

uint64_t load_be64(const uint8_t *p)
{
    uint64_t v = 0;
    for (int i = 0; i < 8; ++i)
        v = (v << 8) | p[i];
    return v;
}

uint32_t load_be32(const uint8_t *p)
{
    return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | (uint32_t)p[3];
}

std::string describe_fingerprint(int64_t fp)
{
    char buf[64];
    std::snprintf(buf, sizeof buf, "0x%016llx", (unsigned long long)(uint64_t)fp);
    return buf;
}

/* The type a fingerprint belongs to, for messages that arrive on the wrong
 * channel. */
std::string name_fingerprint(int64_t fp)
{
    if (fp == fingerprint_keypoint_triplets())
        return "optri.keypoint_triplets_t";
    if (fp == fingerprint_points3d())
        return "optri.points3d_t";
    if (fp == fingerprint_rig_calibration())
        return "optri.rig_calibration_t";
    if (fp == fingerprint_daemon_status())
        return "optri.daemon_status_t";
    if (fp == fingerprint_keypoint_tracks())
        return "optri.keypoint_tracks_t";
    if (fp == fingerprint_track_points())
        return "optri.track_points_t";
    return "fingerprint " + describe_fingerprint(fp);
}

/* The check every parser starts with: the message holds a fingerprint and
 * it is `want`'s.  False with *detail otherwise. */
bool expect_type(const uint8_t *data, size_t size, int64_t want, std::string *detail)
{
    int64_t fp;
    if (!wire_fingerprint(data, size, &fp)) {
        *detail = "message of " + std::to_string(size) + " bytes is too short for an LCM message";
        return false;
    }
    if (fp != want) {
        *detail = "not an " + name_fingerprint(want) + " (" + name_fingerprint(fp) + ")";
        return false;
    }
    return true;
}

} // namespace

bool wire_fingerprint(const uint8_t *data, size_t size, int64_t *fingerprint)
{
    if (data == nullptr || size < 8)
        return false;
    *fingerprint = (int64_t)load_be64(data);
    return true;
}

void WireReader::fail(std::string why)
{
    if (ok_) {
        ok_ = false;
        error_ = std::move(why);
    }
}

bool WireReader::take(size_t n, const uint8_t **p)
{
    if (!ok_)
        return false;
    if (n > size_ - pos_) {
        fail("truncated at byte " + std::to_string(pos_) + " (need " + std::to_string(n) +
             " more, " + std::to_string(size_ - pos_) + " left)");
        return false;
    }
    *p = data_ + pos_;
    pos_ += n;
    return true;
}

bool WireReader::i8(int8_t *v)
{
    const uint8_t *p;
    if (!take(1, &p))
        return false;
    *v = (int8_t)p[0];
    return true;
}

bool WireReader::i32(int32_t *v)
{
    const uint8_t *p;
    if (!take(4, &p))
        return false;
    *v = (int32_t)load_be32(p);
    return true;
}

bool WireReader::i64(int64_t *v)
{
    const uint8_t *p;
    if (!take(8, &p))
        return false;
    *v = (int64_t)load_be64(p);
    return true;
}

bool WireReader::f64(double *v)
{
    const uint8_t *p;
    if (!take(8, &p))
        return false;
    uint64_t bits = load_be64(p);
    std::memcpy(v, &bits, sizeof *v);
    return true;
}

bool WireReader::f64s(double *v, size_t n)
{
    for (size_t i = 0; i < n; ++i)
        if (!f64(&v[i]))
            return false;
    return true;
}

bool WireReader::string(std::string_view *v)
{
    int32_t len;
    size_t at = pos_;
    if (!i32(&len))
        return false;
    if (len < 1) {
        fail("string at byte " + std::to_string(at) + " has length " + std::to_string(len) +
             " (at least 1: the terminator)");
        return false;
    }
    const uint8_t *p;
    if (!take((size_t)len, &p))
        return false;
    if (p[len - 1] != 0) {
        fail("string at byte " + std::to_string(at) + " does not end in its terminator");
        return false;
    }
    if (std::memchr(p, 0, (size_t)len - 1) != nullptr) {
        fail("string at byte " + std::to_string(at) + " holds a NUL byte");
        return false;
    }
    *v = std::string_view((const char *)p, (size_t)len - 1);
    return true;
}

const uint8_t *WireReader::skip(size_t n)
{
    const uint8_t *p;
    return take(n, &p) ? p : nullptr;
}

int64_t TripletsView::point_id_at(size_t i) const
{
    return (int64_t)load_be64(point_id + layout::kTripletPointId * i);
}

void TripletsView::uv_at(size_t i, double x[3][2]) const
{
    const uint8_t *p = uv + layout::kTripletUv * i;
    for (int k = 0; k < 3; ++k)
        for (int c = 0; c < 2; ++c, p += 4) {
            uint32_t bits = load_be32(p);
            float f;
            std::memcpy(&f, &bits, sizeof f);
            x[k][c] = (double)f;
        }
}

namespace
{

/* num_points of a decoded header against --max-points (before anything
 * that depends on it) and the bytes left, which must be exactly
 * per_point each: every byte accounted for.  num_points fits in 31 bits and
 * per_point is small, so the product fits in size_t. */
ParseResult check_arrays(int32_t num_points, int64_t max_points, size_t per_point, size_t remaining,
                         const std::string &what, std::string *detail)
{
    if (num_points < 0) {
        *detail = "num_points is " + std::to_string(num_points);
        return ParseResult::malformed;
    }
    if ((int64_t)num_points > max_points) {
        *detail = "num_points " + std::to_string(num_points) + " is above --max-points " +
                  std::to_string(max_points);
        return ParseResult::too_many_points;
    }
    const size_t need = (size_t)num_points * per_point;
    if (remaining != need) {
        *detail = "num_points " + std::to_string(num_points) + what + " needs " +
                  std::to_string(need) + " bytes of arrays, the message has " +
                  std::to_string(remaining);
        return ParseResult::malformed;
    }
    return ParseResult::ok;
}

} // namespace

ParseResult parse_triplets(const uint8_t *data, size_t size, int64_t max_points, TripletsView *view,
                           HeaderState *header, std::string *detail)
{
    *view = TripletsView();
    *header = HeaderState::none;
    if (!expect_type(data, size, fingerprint_keypoint_triplets(), detail))
        return ParseResult::malformed;
    WireReader r(data + 8, size - 8);
    TripletsView v;
    r.i64(&v.utime);
    r.i64(&v.seq);
    r.string(&v.rig);
    for (int k = 0; k < 3; ++k)
        r.i8(&v.cameras[k]);
    r.i32(&v.num_points);
    if (!r.ok()) {
        *detail = "header: " + r.error();
        return ParseResult::malformed;
    }
    *view = v;
    *header = HeaderState::decoded;
    ParseResult pr =
        check_arrays(v.num_points, max_points, layout::kTripletPerPoint, r.remaining(), "", detail);
    if (pr != ParseResult::ok)
        return pr;
    view->point_id = r.skip((size_t)v.num_points * layout::kTripletPointId);
    view->uv = r.skip((size_t)v.num_points * layout::kTripletUv);
    return ParseResult::ok;
}

int64_t TracksView::point_id_at(size_t i) const
{
    return (int64_t)load_be64(point_id + layout::kTrackPointId * i);
}

uint32_t TracksView::mask_at(size_t i) const
{
    return load_be32(mask + layout::kTrackMask * i);
}

void TracksView::uv_at(size_t i, double (*x)[2]) const
{
    const uint8_t *p = uv + layout::kTrackUvPerCamera * (size_t)num_cameras * i;
    for (int k = 0; k < num_cameras; ++k)
        for (int c = 0; c < 2; ++c, p += 4) {
            uint32_t bits = load_be32(p);
            float f;
            std::memcpy(&f, &bits, sizeof f);
            x[k][c] = (double)f;
        }
}

ParseResult parse_tracks(const uint8_t *data, size_t size, int64_t max_points, int max_cameras,
                         TracksView *view, HeaderState *header, std::string *detail)
{
    *view = TracksView();
    *header = HeaderState::none;
    if (!expect_type(data, size, fingerprint_keypoint_tracks(), detail))
        return ParseResult::malformed;
    WireReader r(data + 8, size - 8);
    TracksView v;
    r.i64(&v.utime);
    r.i64(&v.seq);
    r.string(&v.rig);
    r.i32(&v.num_cameras);
    if (!r.ok()) {
        *detail = "header: " + r.error();
        return ParseResult::malformed;
    }
    if (v.num_cameras < 2 || v.num_cameras > max_cameras || v.num_cameras > kMaxTrackCameras) {
        *detail = "num_cameras is " + std::to_string(v.num_cameras) + " (2 .. " +
                  std::to_string(max_cameras < kMaxTrackCameras ? max_cameras : kMaxTrackCameras) +
                  ")";
        /* The fields before it are decoded; the cameras are not. */
        v.num_cameras = 0;
        *view = v;
        *header = HeaderState::decoded;
        return ParseResult::malformed;
    }
    for (int k = 0; k < v.num_cameras; ++k)
        r.i8(&v.cameras[k]);
    r.i8(&v.covariance);
    r.i32(&v.num_points);
    if (!r.ok()) {
        *detail = "header: " + r.error();
        return ParseResult::malformed;
    }
    *view = v;
    *header = HeaderState::decoded;
    /* A flag: any other value is a broken publisher, not a request. */
    if (v.covariance != 0 && v.covariance != 1) {
        *detail = "covariance is " + std::to_string(v.covariance) + " (0 or 1)";
        return ParseResult::malformed;
    }
    const size_t uv_per_point = layout::kTrackUvPerCamera * (size_t)v.num_cameras;
    ParseResult pr = check_arrays(
        v.num_points, max_points, layout::kTrackPointId + layout::kTrackMask + uv_per_point,
        r.remaining(), " with " + std::to_string(v.num_cameras) + " cameras", detail);
    if (pr != ParseResult::ok)
        return pr;
    view->point_id = r.skip((size_t)v.num_points * layout::kTrackPointId);
    view->mask = r.skip((size_t)v.num_points * layout::kTrackMask);
    view->uv = r.skip((size_t)v.num_points * uv_per_point);
    return ParseResult::ok;
}

int64_t Points3dView::point_id_at(size_t i) const
{
    return (int64_t)load_be64(point_id + layout::kPoints3dPointId * i);
}

void Points3dView::xyz_at(size_t i, double X[3]) const
{
    for (int c = 0; c < 3; ++c) {
        uint64_t bits = load_be64(xyz + layout::kPoints3dXyz * i + 8 * (size_t)c);
        std::memcpy(&X[c], &bits, sizeof X[c]);
    }
}

float Points3dView::err_px2_at(size_t i) const
{
    uint32_t bits = load_be32(err_px2 + layout::kPoints3dErr * i);
    float f;
    std::memcpy(&f, &bits, sizeof f);
    return f;
}

bool parse_points3d(const uint8_t *data, size_t size, Points3dView *view, std::string *detail)
{
    *view = Points3dView();
    if (!expect_type(data, size, fingerprint_points3d(), detail))
        return false;
    WireReader r(data + 8, size - 8);
    Points3dView v;
    r.i64(&v.utime);
    r.i64(&v.seq);
    r.string(&v.rig);
    for (int k = 0; k < 3; ++k)
        r.i8(&v.cameras[k]);
    r.i64(&v.out_seq);
    r.i64(&v.calibration_version);
    r.i32(&v.num_points);
    if (!r.ok() || v.num_points < 0) {
        *detail = r.ok() ? "num_points is " + std::to_string(v.num_points) : r.error();
        return false;
    }
    /* A count the bytes cannot hold is refused before any view is made
     * from it (the fields after the arrays are checked as they are read). */
    const size_t n = (size_t)v.num_points;
    if (n > r.remaining() / layout::kPoints3dPerPoint) {
        *detail = "num_points " + std::to_string(n) + " does not fit in the message";
        return false;
    }
    v.point_id = r.skip(layout::kPoints3dPointId * n);
    v.xyz = r.skip(layout::kPoints3dXyz * n);
    v.err_px2 = r.skip(layout::kPoints3dErr * n);
    v.status = reinterpret_cast<const int8_t *>(r.skip(layout::kPoints3dStatus * n));
    r.i8(&v.message_status);
    r.i32(&v.latency_us);
    r.string(&v.detail);
    r.string(&v.daemon);
    if (!r.ok()) {
        *detail = r.error();
        return false;
    }
    if (r.remaining() != 0) {
        *detail = std::to_string(r.remaining()) + " bytes after the last field";
        return false;
    }
    *view = v;
    return true;
}

bool parse_status_summary(const uint8_t *data, size_t size, size_t max_channels,
                          StatusSummary *out, std::string *detail)
{
    *out = StatusSummary();
    if (!expect_type(data, size, fingerprint_daemon_status(), detail))
        return false;
    WireReader r(data + 8, size - 8);
    int64_t skip64;
    int8_t exiting = 0;
    std::string_view daemon, regex;
    r.i64(&skip64); /* utime */
    r.string(&daemon);
    r.string(&regex);
    r.i64(&skip64); /* uptime_us */
    r.i8(&exiting);
    for (int k = 0; k < layout::kStatusCounters; ++k)
        r.i64(&skip64);
    r.i64(&out->interval_us);
    r.skip(layout::kStatusIntervalToChannels);
    int32_t num_channels = 0;
    r.i32(&num_channels);
    if (!r.ok() || num_channels < 0) {
        *detail = r.ok() ? "num_channels is " + std::to_string(num_channels) : r.error();
        return false;
    }
    out->daemon = std::string(daemon);
    out->exiting = exiting != 0;
    for (int32_t i = 0; i < num_channels && r.ok(); ++i) {
        std::string_view ch;
        if (r.string(&ch) && out->channels.size() < max_channels)
            out->channels.emplace_back(ch);
    }
    if (!r.ok()) {
        *detail = r.error();
        return false;
    }
    return true;
}

namespace
{

bool parse_camera(WireReader &r, const CalibrationLimits &limits, size_t index, CameraFields *c,
                  std::string *detail)
{
    std::string_view name;
    int32_t n_dist = 0;
    r.string(&name);
    r.i32(&c->width);
    r.i32(&c->height);
    r.f64s(&c->K[0][0], 9);
    r.i32(&n_dist);
    if (!r.ok()) {
        *detail = "cameras[" + std::to_string(index) + "]: " + r.error();
        return false;
    }
    c->name = std::string(name);
    if (n_dist < 0 || n_dist > limits.max_distortion) {
        *detail = "cameras[" + std::to_string(index) + "]: num_distortion is " +
                  std::to_string(n_dist) + " (0 .. " + std::to_string(limits.max_distortion) + ")";
        return false;
    }
    c->distortion.resize((size_t)n_dist);
    r.f64s(c->distortion.data(), (size_t)n_dist);
    r.f64s(&c->R[0][0], 9);
    r.f64s(c->t, 3);
    if (!r.ok()) {
        *detail = "cameras[" + std::to_string(index) + "]: " + r.error();
        return false;
    }
    return true;
}

} // namespace

bool parse_rig_calibration(const uint8_t *data, size_t size, const CalibrationLimits &limits,
                           RigCalibrationFields *out, std::string *detail)
{
    *out = RigCalibrationFields();
    if (!expect_type(data, size, fingerprint_rig_calibration(), detail))
        return false;
    WireReader r(data + 8, size - 8);
    std::string_view rig;
    int32_t n_cameras = 0;
    r.i64(&out->utime);
    r.string(&rig);
    r.i64(&out->version);
    r.i32(&n_cameras);
    if (!r.ok()) {
        *detail = "header: " + r.error();
        return false;
    }
    out->rig = std::string(rig);
    if (n_cameras < 0 || n_cameras > limits.max_cameras) {
        *detail = "num_cameras is " + std::to_string(n_cameras) + " (0 .. " +
                  std::to_string(limits.max_cameras) + ")";
        return false;
    }
    /* A count the bytes cannot hold is refused before reserving for it. */
    if ((size_t)n_cameras > r.remaining() / layout::kMinCamera) {
        *detail = "num_cameras " + std::to_string(n_cameras) + " cannot fit in the " +
                  std::to_string(r.remaining()) + " bytes left";
        return false;
    }
    out->cameras.resize((size_t)n_cameras);
    for (size_t i = 0; i < (size_t)n_cameras; ++i)
        if (!parse_camera(r, limits, i, &out->cameras[i], detail))
            return false;
    if (r.remaining() != 0) {
        *detail = std::to_string(r.remaining()) + " bytes after the last camera";
        return false;
    }
    return true;
}

} // namespace optrid
