/*
 * handler.hpp -- one input message in, exactly one encoded answer out
 * (optri.points3d_t or optri.track_points_t).  No LCM calls: the unit tests, the memq:// tests
 * and the fuzz target drive it directly, and the loop (loop.hpp) only moves
 * bytes between it and the bus.
 *
 * A message goes through four phases, so that the loop can answer broken
 * messages at once on its receiving thread and spread the points of good
 * ones over its workers:
 *
 *   check()   the header only (O(1), allocates nothing that depends on the
 *             input): decode, --max-points, the rig, the camera indices.
 *             A message that fails gets its answer from answer_without_points().
 *   begin()   the workspace, and the cached core rig of the camera triple;
 *   work()    points [lo, hi): convert, undistort (undistort.hpp), one
 *             optri_rig_triangulate_batch() call, per-point statuses.
 *             Disjoint ranges may run on different threads at once.
 *   finish()  encode the answer.
 *
 * handle() runs all of them in the calling thread.
 *
 * Input types.  The first 8 bytes (the LCM fingerprint) select the input
 * type: optri.keypoint_triplets_t (three cameras, answered with
 * optri.points3d_t) or optri.keypoint_tracks_t (2 .. 16 cameras, a camera
 * mask per point, optionally the covariance; answered with
 * optri.track_points_t).  Each has its parse function, its branch in
 * check() and work() and its encoder; the Job, begin() and the loop serve
 * both.
 */
#ifndef OPTRID_HANDLER_HPP
#define OPTRID_HANDLER_HPP

#include <atomic>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "calibration.hpp"
#include "optri/optri.h"
#include "rig_cache.hpp"
#include "wire.hpp"

namespace optrid
{

struct HandlerConfig {
    int64_t max_points = 100000;
    /* An ok point whose err_px2 is above this gets STATUS_REJECTED (and is
     * still sent).  Infinity: off. */
    double max_error_px2 = std::numeric_limits<double>::infinity();
    /* The core's options; n_threads is ignored (the loop spreads work over
     * its own threads, each batch call runs on one). */
    optri_options_t options = optri_options_default();
    /* Every answer carries it (points3d_t.daemon): "host:pid", as in the
     * daemon's status. */
    std::string daemon_id;
};

/* A received message, and what it is to be processed with. */
struct Request {
    const uint8_t *data = nullptr;
    size_t size = 0;
    int64_t recv_utime = 0; /* microseconds, the clock of now_utime() */
    std::shared_ptr<const Calibration> calibration;
};

/* The verdict of check(). */
struct Check {
    int8_t message_status = 0; /* points3d_t MESSAGE_*; MESSAGE_OK: triangulate */
    std::string detail;        /* why, when not MESSAGE_OK */
    HeaderState header = HeaderState::none;
    bool tracks = false;            /* a keypoint_tracks_t (answered with track_points_t) */
    TripletsView view;              /* a triplets message; for tracks, utime and seq only */
    TracksView tview;               /* a tracks message */
    std::string rig_name;           /* copied from the input when decoded */
    std::shared_ptr<const Rig> rig; /* when the rig was found */
    int n_cams = 3;                 /* cameras of the message */
    int camera_index[kCoreRigMaxCameras] = {}; /* checked when MESSAGE_OK */
};

/* What an answer said, for the daemon's statistics. */
struct Outcome {
    int8_t message_status = 0;
    int64_t seq = 0;
    bool seq_known = false;
    int32_t num_points = 0;
    int64_t points_ok = 0, points_flagged = 0, points_failed = 0;
    int32_t latency_us = 0;
    std::string detail;
};

/* The state of one message between begin() and finish(); reusable. */
struct Job {
    Check check;
    int64_t recv_utime = 0;
    std::shared_ptr<const CoreRig> core;
    size_t n = 0;
    std::vector<double> x;       /* n * n_cams points: x[(i * n_cams + k) * 2 + c] */
    std::vector<uint32_t> mask;  /* tracks: n core masks (bit k: cameras[k]) */
    std::vector<uint32_t> views; /* tracks: n, the cameras each point used */
    std::vector<double> cov;     /* tracks with covariance: n * 9 */
    std::vector<double> sigma;   /* tracks with covariance: n */
    /* The core's answers (optri_rig_triangulate_points: X goes straight
     * into xyz below). */
    std::vector<double> core_err;            /* n */
    std::vector<optri_status_t> core_status; /* n */
    std::vector<uint8_t> undistort_failed;
    /* The answer's arrays. */
    std::vector<int64_t> point_id;
    std::vector<double> xyz;
    std::vector<float> err_px2;
    std::vector<int8_t> status;
    /* Set by work() when OpenCV or the allocator failed: the answer becomes
     * MESSAGE_INTERNAL_ERROR. */
    std::atomic<bool> failed{false};
    std::string failure; /* written once, by the thread that set `failed` */
};

/* Microseconds since the epoch (CLOCK_REALTIME, the clock of LCM's receive
 * timestamps). */
int64_t now_utime();

class Handler
{
  public:
    Handler(const HandlerConfig &config, CoreRigCache *cache);

    /* Phase 1: decode and check the header; allocates nothing that depends
     * on the input's size. */
    void check(const Request &req, Check *out) const;

    /* The answer to a message that is not triangulated: check()'s verdict,
     * or `message_status` (e.g. MESSAGE_OVERLOADED) with `detail` when it is
     * not 0.  Zero points. */
    void answer_without_points(const Check &check, int8_t message_status, const std::string &detail,
                               int64_t out_seq, int64_t recv_utime, int64_t now,
                               std::vector<uint8_t> *out, Outcome *outcome) const;

    /* Phase 2: the workspace and the core rig for a message check() passed.
     * false (with job->failure) when the core rig cannot be made or memory
     * runs out; the message is then answered by finish() as an internal
     * error. */
    bool begin(Job *job, const Request &req, const Check &check) const;

    /* Phase 3: points [lo, hi) of the job.  Thread-safe for disjoint
     * ranges. */
    void work(Job *job, size_t lo, size_t hi) const;

    /* Phase 4: encode the job's answer. */
    void finish(Job *job, int64_t out_seq, int64_t now, std::vector<uint8_t> *out,
                Outcome *outcome) const;

    /* All phases in the calling thread: bytes in, one answer out. */
    void handle(const Request &req, int64_t out_seq, std::vector<uint8_t> *out,
                Outcome *outcome) const;

    const HandlerConfig &config() const { return config_; }

  private:
    void check_tracks(const Request &req, Check *out) const;
    void check_rig_cameras(const Request &req, ParseResult pr, const int8_t *cameras,
                           Check *out) const;

    HandlerConfig config_;
    CoreRigCache *cache_;
};

} // namespace optrid

#endif
