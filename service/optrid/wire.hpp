/*
 * wire.hpp -- read LCM-encoded input messages without trusting them.
 *
 * Every byte that reaches optrid from the bus may be hostile, so nothing is
 * allocated or copied before the sizes it implies have been checked against
 * the bytes that are there.  lcm-gen's decoders (LCM 1.3.1) are not used for
 * input: they allocate from counts read off the wire before comparing them
 * with the message length (a negative or huge num_points becomes a huge
 * malloc, or a throwing std::vector::resize), they do not check that a
 * string ends in its terminator, and they decode `float uv[n][3][2]` into
 * 4n + 1 separate allocations.  The reader here gives views into the
 * caller's buffer instead; the layout is LCM's: big-endian numbers, a
 * string as int32 length (terminator included), its bytes and a NUL, a
 * nested type without its own fingerprint.  tests/optrid/wire_test.cpp
 * checks it against the generated encoders.
 */
#ifndef OPTRID_WIRE_HPP
#define OPTRID_WIRE_HPP

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace optrid
{

/* LCM fingerprints of the generated types (the first 8 bytes of a message). */
int64_t fingerprint_keypoint_triplets();
int64_t fingerprint_points3d();
int64_t fingerprint_rig_calibration();
int64_t fingerprint_daemon_status();
int64_t fingerprint_keypoint_tracks();
int64_t fingerprint_track_points();

/*
 * Layout sizes, in bytes, derived from the field lists of lcmtypes/.
 * LCM encodes int8, int32, int64, float and double in 1, 4, 8, 4 and 8
 * bytes, a string as an int32 length, its bytes and a NUL (5 bytes when
 * empty), and a nested type without its fingerprint.
 * tests/optrid/wire_test.cpp derives each again from the getEncodedSize()
 * of lcm-gen's C++ types.
 */
namespace layout
{
/* keypoint_triplets_t, per point: int64 point_id, float uv[3][2]. */
constexpr size_t kTripletPointId = 8;
constexpr size_t kTripletUv = 3 * 2 * 4;
constexpr size_t kTripletPerPoint = kTripletPointId + kTripletUv; /* 32 */

/* keypoint_tracks_t, per point: int64 point_id, int32 mask, and per camera
 * float uv[..][2]. */
constexpr size_t kTrackPointId = 8;
constexpr size_t kTrackMask = 4;
constexpr size_t kTrackUvPerCamera = 2 * 4;

/* points3d_t, per point: int64 point_id, double xyz[3], float err_px2,
 * int8 status. */
constexpr size_t kPoints3dPointId = 8;
constexpr size_t kPoints3dXyz = 3 * 8;
constexpr size_t kPoints3dErr = 4;
constexpr size_t kPoints3dStatus = 1;
constexpr size_t kPoints3dPerPoint =
    kPoints3dPointId + kPoints3dXyz + kPoints3dErr + kPoints3dStatus; /* 37 */

/* The smallest camera_t: string name "" (4 + 1), int32 width and height
 * (4 + 4), double K[3][3] (72), int32 num_distortion (4) with no
 * distortion, double R[3][3] (72) and t[3] (24). */
constexpr size_t kMinCamera = 5 + 4 + 4 + 72 + 4 + 72 + 24; /* 185 */

/* daemon_status_t: the int64 counters between exiting and interval_us,
 * received .. ignored (10) and points .. points_failed (4). */
constexpr int kStatusCounters = 10 + 4; /* 14 */
/* daemon_status_t, between interval_us and num_channels: double
 * messages_per_second and points_per_second (2 * 8); int32
 * latency_p50_us, latency_p99_us, latency_max_us, queue_depth,
 * queue_capacity and threads (6 * 4). */
constexpr size_t kStatusIntervalToChannels = 2 * 8 + 6 * 4; /* 40 */
} // namespace layout

/* The fingerprint of a message, or false when it is shorter than 8 bytes. */
bool wire_fingerprint(const uint8_t *data, size_t size, int64_t *fingerprint);

/* Bounded big-endian reads from [data, data + size).  After the first
 * failed read every later read fails too, so a sequence of reads needs one
 * check at the end. */
class WireReader
{
  public:
    WireReader(const uint8_t *data, size_t size) : data_(data), size_(size) {}

    bool i8(int8_t *v);
    bool i32(int32_t *v);
    bool i64(int64_t *v);
    bool f64(double *v);
    bool f64s(double *v, size_t n);
    /* An LCM string: its length must be >= 1, fit in what is left, and end
     * in the terminator; an embedded NUL is refused too (C, C++ and Python
     * decoders would disagree on where it ends).  The view excludes the
     * terminator. */
    bool string(std::string_view *v);
    /* n bytes left unread; returns where they start. */
    const uint8_t *skip(size_t n);

    bool ok() const { return ok_; }
    size_t remaining() const { return ok_ ? size_ - pos_ : 0; }
    size_t position() const { return pos_; }
    /* What went wrong first, e.g. "truncated at byte 40 (need 8 more, 3 left)". */
    const std::string &error() const { return error_; }

  private:
    bool take(size_t n, const uint8_t **p);
    void fail(std::string why);

    const uint8_t *data_;
    size_t size_;
    size_t pos_ = 0;
    bool ok_ = true;
    std::string error_;
};

/* A keypoint_triplets_t, as views into the message bytes. */
struct TripletsView {
    int64_t utime = 0;
    int64_t seq = 0;
    std::string_view rig;
    int8_t cameras[3] = {0, 0, 0};
    int32_t num_points = 0;
    const uint8_t *point_id = nullptr; /* num_points big-endian int64 */
    const uint8_t *uv = nullptr;       /* num_points * 6 big-endian float */

    int64_t point_id_at(size_t i) const;
    /* Point i's three keypoints, converted to double: x[k][0..1]. */
    void uv_at(size_t i, double x[3][2]) const;
};

enum class ParseResult {
    ok = 0,
    malformed,      /* not this type, truncated, a bad string, num_points < 0 or a lie */
    too_many_points /* num_points above the limit (the header fields are filled in) */
};

/* How far the header got: the fields of an answer to a broken message are
 * copied from the input only when they could be decoded. */
enum class HeaderState {
    none = 0, /* nothing decoded: echo zeros */
    decoded   /* utime, seq, rig, cameras and num_points are valid */
};

/*
 * Parse a keypoint_triplets_t.  Only the header is read; the arrays are
 * checked by their sizes, which must account for every byte of the message
 * (no more, no less).  max_points is checked before anything else that
 * depends on num_points.
 *
 * @param[out] view    the fields; the header ones are valid whenever
 *                     *header == HeaderState::decoded.
 * @param[out] header  how far decoding got.
 * @param[out] detail  on failure, what is wrong.
 */
ParseResult parse_triplets(const uint8_t *data, size_t size, int64_t max_points, TripletsView *view,
                           HeaderState *header, std::string *detail);

/* Most cameras one keypoint_tracks_t may name (its documented limit; the
 * core's OPTRI_MAX_VIEWS may be lower, and is checked too). */
constexpr int kMaxTrackCameras = 16;

/* A keypoint_tracks_t, as views into the message bytes. */
struct TracksView {
    int64_t utime = 0;
    int64_t seq = 0;
    std::string_view rig;
    int32_t num_cameras = 0;
    int8_t cameras[kMaxTrackCameras] = {};
    int8_t covariance = 0;
    int32_t num_points = 0;
    const uint8_t *point_id = nullptr; /* num_points big-endian int64 */
    const uint8_t *mask = nullptr;     /* num_points big-endian int32 */
    const uint8_t *uv = nullptr;       /* num_points * num_cameras * 2 big-endian float */

    int64_t point_id_at(size_t i) const;
    uint32_t mask_at(size_t i) const;
    /* Point i's num_cameras keypoints, converted to double: x[k][0..1]. */
    void uv_at(size_t i, double (*x)[2]) const;
};

/*
 * Parse a keypoint_tracks_t, as parse_triplets(): the header only, the
 * arrays checked by their sizes (every byte accounted for), max_points
 * before anything that depends on num_points.  num_cameras must be 2 ..
 * min(max_cameras, kMaxTrackCameras); the camera indices and masks are the
 * handler's to check.
 */
ParseResult parse_tracks(const uint8_t *data, size_t size, int64_t max_points, int max_cameras,
                         TracksView *view, HeaderState *header, std::string *detail);

/* A points3d_t (optrid's answer), as views into the message bytes: for
 * programs that listen to answers (optri-replay) and must not trust the
 * bus either. */
struct Points3dView {
    int64_t utime = 0, seq = 0;
    std::string_view rig;
    int8_t cameras[3] = {0, 0, 0};
    int64_t out_seq = 0, calibration_version = 0;
    int32_t num_points = 0;
    const uint8_t *point_id = nullptr; /* n big-endian int64 */
    const uint8_t *xyz = nullptr;      /* 3n big-endian double */
    const uint8_t *err_px2 = nullptr;  /* n big-endian float */
    const int8_t *status = nullptr;    /* n */
    int8_t message_status = 0;
    int32_t latency_us = 0;
    std::string_view detail;
    std::string_view daemon; /* the answering daemon's id */

    int64_t point_id_at(size_t i) const;
    void xyz_at(size_t i, double X[3]) const;
    float err_px2_at(size_t i) const;
};

/* Parse a points3d_t (every byte accounted for); false with *detail. */
bool parse_points3d(const uint8_t *data, size_t size, Points3dView *view, std::string *detail);

/* What a daemon learns from another daemon's daemon_status_t: who it is,
 * whether it is leaving, and the input channels it has answered.  The
 * fields after the channel list are not read. */
struct StatusSummary {
    std::string daemon;
    bool exiting = false;
    int64_t interval_us = 0;
    std::vector<std::string> channels;
};

/* Parse the start of a daemon_status_t up to its channel list; false with
 * *detail.  At most max_channels names are kept. */
bool parse_status_summary(const uint8_t *data, size_t size, size_t max_channels,
                          StatusSummary *out, std::string *detail);

/* A camera_t as decoded, before it is checked (calibration.hpp does that). */
struct CameraFields {
    std::string name;
    int32_t width = 0, height = 0;
    double K[3][3] = {};
    std::vector<double> distortion;
    double R[3][3] = {};
    double t[3] = {};
};

/* A rig_calibration_t as decoded. */
struct RigCalibrationFields {
    int64_t utime = 0;
    std::string rig;
    int64_t version = 0;
    std::vector<CameraFields> cameras;
};

/* Limits on a rig_calibration_t, checked before allocating. */
struct CalibrationLimits {
    int32_t max_cameras;
    int32_t max_distortion;
};

/* Parse a rig_calibration_t (every byte accounted for); false with *detail
 * on any problem. */
bool parse_rig_calibration(const uint8_t *data, size_t size, const CalibrationLimits &limits,
                           RigCalibrationFields *out, std::string *detail);

} // namespace optrid

#endif
