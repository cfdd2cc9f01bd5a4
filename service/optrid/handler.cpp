/*
 * handler.cpp -- check, triangulate, encode.
 */
#include "handler.hpp"

#include <cmath>
#include <ctime>
#include <new>
#include <stdexcept>

#include <opencv2/core.hpp>

#include "optri_points3d_t.h"
#include "optri_track_points_t.h"
#include "undistort.hpp"

namespace optrid
{

/* The answer's point statuses are the core's codes: the type's constants
 * must stay equal to the enum. */
static_assert(OPTRI_POINTS3D_T_STATUS_OK == OPTRI_OK, "status mirror");
static_assert(OPTRI_POINTS3D_T_STATUS_NOT_CONVERGED == OPTRI_NOT_CONVERGED, "status mirror");
static_assert(OPTRI_POINTS3D_T_STATUS_BEHIND_CAMERA == OPTRI_BEHIND_CAMERA, "status mirror");
static_assert(OPTRI_POINTS3D_T_STATUS_DEGENERATE == OPTRI_DEGENERATE, "status mirror");
static_assert(OPTRI_POINTS3D_T_STATUS_ERR_NULL == OPTRI_ERR_NULL, "status mirror");
static_assert(OPTRI_POINTS3D_T_STATUS_ERR_SIZE == OPTRI_ERR_SIZE, "status mirror");
static_assert(OPTRI_POINTS3D_T_STATUS_ERR_NONFINITE == OPTRI_ERR_NONFINITE, "status mirror");
static_assert(OPTRI_POINTS3D_T_STATUS_ERR_CAMERA == OPTRI_ERR_CAMERA, "status mirror");
static_assert(OPTRI_POINTS3D_T_STATUS_ERR_OPTION == OPTRI_ERR_OPTION, "status mirror");
static_assert(OPTRI_POINTS3D_T_STATUS_ERR_UNSUPPORTED == OPTRI_ERR_UNSUPPORTED, "status mirror");

int64_t now_utime()
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    return (int64_t)ts.tv_sec * 1000000 + ts.tv_nsec / 1000;
}

namespace
{

int32_t latency(int64_t recv_utime, int64_t now)
{
    /* The realtime clock may step (NTP): never report a negative latency,
     * and saturate instead of wrapping. */
    int64_t d = now - recv_utime;
    if (d < 0 || recv_utime <= 0)
        return 0;
    return d > INT32_MAX ? INT32_MAX : (int32_t)d;
}

/* lcm_coretypes.h copies arrays with memcpy, and memcpy from NULL is
 * undefined even for zero bytes: an empty array of an answer points here
 * instead (one per encoding; never read, as its count is 0). */
struct EmptyArrays {
    int64_t id = 0;
    double xyz[3] = {0, 0, 0};
    double *xyz_row = xyz;
    float f[6] = {0, 0, 0, 0, 0, 0};
    float *f_row = f;
    int8_t status = 0;
    int32_t views = 0;

    EmptyArrays() = default;
    EmptyArrays(const EmptyArrays &) = delete; /* the rows point into it */
    EmptyArrays &operator=(const EmptyArrays &) = delete;
};

/* Fill in the fields every answer has. */
void fill_header(const Check &check, int64_t out_seq, optri_points3d_t *msg)
{
    if (check.header == HeaderState::decoded) {
        msg->utime = check.view.utime;
        msg->seq = check.view.seq;
        for (int k = 0; k < 3; ++k)
            msg->cameras[k] = check.view.cameras[k];
    }
    msg->rig = const_cast<char *>(check.rig_name.c_str());
    msg->out_seq = out_seq;
    msg->calibration_version = check.rig ? check.rig->version : -1;
}

/* The answer to a keypoint_tracks_t: its header from the check, and the
 * arrays of a job (NULL: no points). */
void encode_tracks(const Check &check, const Job *job, int64_t out_seq, int8_t message_status,
                   const std::string &detail, int32_t latency_us, const std::string &daemon,
                   std::vector<uint8_t> *out)
{
    optri_track_points_t msg = {};
    int8_t cams[kMaxTrackCameras] = {};
    if (check.header == HeaderState::decoded) {
        msg.utime = check.tview.utime;
        msg.seq = check.tview.seq;
        msg.num_cameras = check.tview.num_cameras;
        for (int k = 0; k < msg.num_cameras; ++k)
            cams[k] = check.tview.cameras[k];
    }
    msg.cameras = cams;
    msg.rig = const_cast<char *>(check.rig_name.c_str());
    msg.out_seq = out_seq;
    msg.calibration_version = check.rig ? check.rig->version : -1;
    EmptyArrays none;
    msg.point_id = &none.id, msg.xyz = &none.xyz_row, msg.err_px2 = none.f;
    msg.status = &none.status, msg.views = &none.views, msg.covariance = &none.f_row;
    msg.sigma_px = none.f;
    thread_local std::vector<double *> rows;
    thread_local std::vector<float *> cov_rows;
    thread_local std::vector<float> cov6, sig;
    thread_local std::vector<int32_t> views;
    if (job != nullptr && job->n > 0) {
        const size_t n = job->n;
        rows.resize(n);
        views.resize(n);
        for (size_t i = 0; i < n; ++i) {
            rows[i] = const_cast<double *>(&job->xyz[i * 3]);
            views[i] = (int32_t)job->views[i];
        }
        msg.num_points = (int32_t)n;
        msg.point_id = const_cast<int64_t *>(job->point_id.data());
        msg.xyz = rows.data();
        msg.err_px2 = const_cast<float *>(job->err_px2.data());
        msg.status = const_cast<int8_t *>(job->status.data());
        msg.views = views.data();
        if (check.tview.covariance) {
            static const int r[6] = {0, 0, 0, 1, 1, 2}, c[6] = {0, 1, 2, 1, 2, 2};
            cov6.resize(n * 6);
            cov_rows.resize(n);
            sig.resize(n);
            for (size_t i = 0; i < n; ++i) {
                for (int m = 0; m < 6; ++m)
                    cov6[i * 6 + (size_t)m] = (float)job->cov[i * 9 + (size_t)(3 * r[m] + c[m])];
                cov_rows[i] = &cov6[i * 6];
                sig[i] = (float)job->sigma[i];
            }
            msg.num_covariance = (int32_t)n;
            msg.covariance = cov_rows.data();
            msg.sigma_px = sig.data();
        }
    }
    msg.message_status = message_status;
    msg.latency_us = latency_us;
    msg.detail = const_cast<char *>(detail.c_str());
    msg.daemon = const_cast<char *>(daemon.c_str());
    int size = optri_track_points_t_encoded_size(&msg);
    out->resize((size_t)size);
    int n = optri_track_points_t_encode(out->data(), 0, size, &msg);
    if (n != size)
        throw std::logic_error("track_points_t encoding failed");
}

/* A point's mask names two or more of the message's nc cameras and no
 * other: else the point is STATUS_ERR_SIZE, and none of its keypoints is
 * undistorted (a failure there would hide the reason). */
bool usable_mask(uint32_t m, size_t nc)
{
    return (nc >= 32 || (m >> nc) == 0) && (m & (m - 1u)) != 0;
}

void encode(optri_points3d_t msg, std::vector<uint8_t> *out)
{
    EmptyArrays none;
    if (msg.num_points == 0) {
        msg.point_id = &none.id;
        msg.xyz = &none.xyz_row;
        msg.err_px2 = none.f;
        msg.status = &none.status;
    }
    int size = optri_points3d_t_encoded_size(&msg);
    out->resize((size_t)size);
    int n = optri_points3d_t_encode(out->data(), 0, size, &msg);
    /* Sizes come from our own arrays; a mismatch is a bug, not bad input. */
    if (n != size)
        throw std::logic_error("points3d_t encoding failed");
}

std::string rig_list(const Calibration &cal)
{
    std::string s;
    size_t shown = 0;
    for (const auto &kv : cal) {
        if (shown == 5) {
            s += ", ... (" + std::to_string(cal.size()) + " rigs)";
            break;
        }
        s += (shown++ ? ", " : "") + kv.first;
    }
    return s.empty() ? "none" : s;
}

void count_status(int8_t st, Outcome *o)
{
    if (st == OPTRI_OK)
        o->points_ok++;
    else if (st > 0)
        o->points_flagged++;
    else
        o->points_failed++;
}

/* The statistics of a job answered MESSAGE_OK, of either type (check()
 * keeps both types' seq in view.seq). */
Outcome ok_outcome(const Job &job, int32_t latency_us)
{
    Outcome o;
    o.message_status = OPTRI_POINTS3D_T_MESSAGE_OK;
    o.seq_known = true;
    o.seq = job.check.view.seq;
    o.num_points = (int32_t)job.n;
    o.latency_us = latency_us;
    for (size_t i = 0; i < job.n; ++i)
        count_status(job.status[i], &o);
    return o;
}

} // namespace

Handler::Handler(const HandlerConfig &config, CoreRigCache *cache) : config_(config), cache_(cache)
{
    config_.options.n_threads = 1;
}

void Handler::check(const Request &req, Check *out) const
{
    *out = Check();
    int64_t fp = 0;
    if (wire_fingerprint(req.data, req.size, &fp) && fp == fingerprint_keypoint_tracks()) {
        check_tracks(req, out);
        return;
    }
    ParseResult pr = parse_triplets(req.data, req.size, config_.max_points, &out->view,
                                    &out->header, &out->detail);
    if (out->header == HeaderState::decoded)
        out->rig_name = std::string(out->view.rig);
    out->n_cams = 3;
    check_rig_cameras(req, pr, out->view.cameras, out);
}

/* The header of a keypoint_tracks_t: as for triplets, with 2 .. 16
 * distinct cameras. */
void Handler::check_tracks(const Request &req, Check *out) const
{
    out->tracks = true;
    ParseResult pr = parse_tracks(req.data, req.size, config_.max_points, kCoreRigMaxCameras,
                                  &out->tview, &out->header, &out->detail);
    if (out->header == HeaderState::decoded) {
        out->rig_name = std::string(out->tview.rig);
        /* The loop counts sequence gaps from view.seq, for both types. */
        out->view.utime = out->tview.utime;
        out->view.seq = out->tview.seq;
    }
    out->n_cams = out->tview.num_cameras;
    check_rig_cameras(req, pr, out->tview.cameras, out);
}

/* The rest of check() for either type, from the parse result: the rig by
 * name, then out->n_cams distinct camera indices of it. */
void Handler::check_rig_cameras(const Request &req, ParseResult pr, const int8_t *cameras,
                                Check *out) const
{
    if (pr == ParseResult::malformed) {
        out->message_status = OPTRI_POINTS3D_T_MESSAGE_MALFORMED;
        return;
    }
    if (pr == ParseResult::too_many_points) {
        out->message_status = OPTRI_POINTS3D_T_MESSAGE_TOO_MANY_POINTS;
        return;
    }
    auto it =
        req.calibration ? req.calibration->find(out->rig_name) : Calibration::const_iterator();
    if (!req.calibration || it == req.calibration->end()) {
        out->message_status = OPTRI_POINTS3D_T_MESSAGE_UNKNOWN_RIG;
        out->detail = "rig \"" + out->rig_name + "\" is not in the calibration (rigs: " +
                      (req.calibration ? rig_list(*req.calibration) : std::string("none")) + ")";
        return;
    }
    out->rig = it->second;
    const int n_cams = (int)out->rig->cameras.size();
    for (int k = 0; k < out->n_cams; ++k) {
        int c = cameras[k];
        if (c < 0 || c >= n_cams) {
            out->message_status = OPTRI_POINTS3D_T_MESSAGE_BAD_CAMERA;
            out->detail = "cameras[" + std::to_string(k) + "] = " + std::to_string(c) +
                          " is out of range: rig \"" + out->rig_name + "\" has " +
                          std::to_string(n_cams) + " cameras (0 .. " + std::to_string(n_cams - 1) +
                          ")";
            return;
        }
        for (int j = 0; j < k; ++j)
            if (out->camera_index[j] == c) {
                out->message_status = OPTRI_POINTS3D_T_MESSAGE_BAD_CAMERA;
                out->detail = "cameras[" + std::to_string(k) + "] = " + std::to_string(c) +
                              " repeats cameras[" + std::to_string(j) +
                              "]: the cameras must be distinct";
                return;
            }
        out->camera_index[k] = c;
    }
    out->message_status = OPTRI_POINTS3D_T_MESSAGE_OK;
}

void Handler::answer_without_points(const Check &check, int8_t message_status,
                                    const std::string &detail, int64_t out_seq, int64_t recv_utime,
                                    int64_t now, std::vector<uint8_t> *out, Outcome *outcome) const
{
    const int8_t st = message_status ? message_status : check.message_status;
    const std::string &why = message_status ? detail : check.detail;
    const int32_t lat = latency(recv_utime, now);
    if (check.tracks) {
        encode_tracks(check, nullptr, out_seq, st, why, lat, config_.daemon_id, out);
    } else {
        optri_points3d_t msg = {};
        fill_header(check, out_seq, &msg);
        msg.num_points = 0;
        msg.message_status = st;
        msg.detail = const_cast<char *>(why.c_str());
        msg.latency_us = lat;
        msg.daemon = const_cast<char *>(config_.daemon_id.c_str());
        encode(msg, out);
    }

    *outcome = Outcome();
    outcome->message_status = st;
    outcome->seq_known = check.header == HeaderState::decoded;
    outcome->seq = check.view.seq;
    outcome->latency_us = lat;
    outcome->detail = why;
}

bool Handler::begin(Job *job, const Request &req, const Check &check) const
{
    job->check = check;
    job->recv_utime = req.recv_utime;
    job->core.reset();
    job->failed.store(false);
    job->failure.clear();
    job->n = (size_t)(check.tracks ? check.tview.num_points : check.view.num_points);
    try {
        job->core = cache_->get(check.rig, check.camera_index, check.n_cams, &job->failure);
        if (!job->core) {
            job->failed.store(true);
            return false;
        }
        const size_t n = job->n;
        job->x.resize(n * (size_t)check.n_cams * 2);
        job->mask.resize(n);
        if (check.tracks) {
            job->views.resize(n);
            job->cov.resize(check.tview.covariance ? n * 9 : 0);
            job->sigma.resize(check.tview.covariance ? n : 0);
        }
        job->core_err.resize(n);
        job->core_status.resize(n);
        job->undistort_failed.assign(n, 0);
        job->point_id.resize(n);
        job->xyz.resize(n * 3);
        job->err_px2.resize(n);
        job->status.resize(n);
    } catch (const std::bad_alloc &) {
        job->failure = "out of memory for " + std::to_string(job->n) + " points";
        job->failed.store(true);
        return false;
    }
    return true;
}

/* One chunk of either type: the keypoints read, undistorted, triangulated
 * by one core call with a mask, and given optrid's statuses. */
void Handler::work(Job *job, size_t lo, size_t hi) const
{
    if (job->failed.load() || lo >= hi)
        return;
    const Check &chk = job->check;
    const CoreRig &cr = *job->core;
    const size_t nc = (size_t)cr.n_cams;
    const bool cov = chk.tracks && chk.tview.covariance;
    double(*x)[2] = reinterpret_cast<double(*)[2]>(job->x.data());
    try {
        for (size_t i = lo; i < hi; ++i) {
            if (!chk.tracks) {
                /* Every point has its three views: a NaN is bad input, never
                 * a view the point lacks, so the mask says so (the core would
                 * take a (NaN, NaN) pair for a missing view). */
                chk.view.uv_at(i, &x[i * nc]);
                job->point_id[i] = chk.view.point_id_at(i);
                job->mask[i] = 0x7u;
                continue;
            }
            /* A view a point lacks is never read: NaN before undistortion,
             * and the core skips it by the mask. */
            chk.tview.uv_at(i, &x[i * nc]);
            job->point_id[i] = chk.tview.point_id_at(i);
            job->mask[i] = chk.tview.mask_at(i);
            const bool usable = usable_mask(job->mask[i], nc);
            for (size_t k = 0; k < nc; ++k)
                if (!usable || !(job->mask[i] >> k & 1u))
                    x[i * nc + k][0] = x[i * nc + k][1] = NAN;
        }
        for (size_t k = 0; k < nc; ++k)
            undistort_in_place(*cr.cam[k], &x[lo * nc + k], hi - lo, nc,
                               &job->undistort_failed[lo]);
        /* A point the lens model could not invert goes to the core as NaN,
         * which costs nothing there; its status is set below. */
        for (size_t i = lo; i < hi; ++i)
            if (job->undistort_failed[i])
                for (size_t k = 0; k < nc; ++k)
                    x[i * nc + k][0] = x[i * nc + k][1] = NAN;
        /* The lean output writes X straight into the answer's array. */
        optri_points_out_t out = {};
        out.X_world = reinterpret_cast<double(*)[3]>(&job->xyz[lo * 3]);
        out.err_px2 = &job->core_err[lo];
        out.status = &job->core_status[lo];
        if (chk.tracks)
            out.views = &job->views[lo];
        if (cov) {
            out.covariance = reinterpret_cast<double(*)[3][3]>(&job->cov[lo * 9]);
            out.sigma_px = &job->sigma[lo];
        }
        optri_options_t opt = config_.options;
        opt.sigma_px = 0.0; /* each point's own estimate, as documented */
        optri_status_t st = optri_rig_triangulate_points(&cr.core, &opt, hi - lo, &x[lo * nc],
                                                         &job->mask[lo], &out);
        if (st != OPTRI_OK) {
            bool expected = false;
            if (job->failed.compare_exchange_strong(expected, true))
                job->failure = std::string("the core refused the batch: ") + optri_status_str(st);
            return;
        }
    } catch (const std::exception &e) {
        bool expected = false;
        if (job->failed.compare_exchange_strong(expected, true))
            job->failure = std::string("while triangulating: ") + e.what();
        return;
    }
    for (size_t i = lo; i < hi; ++i) {
        int8_t st = (int8_t)job->core_status[i];
        if (!usable_mask(job->mask[i], nc))
            st = OPTRI_POINTS3D_T_STATUS_ERR_SIZE;
        else if (job->undistort_failed[i])
            st = OPTRI_POINTS3D_T_STATUS_UNDISTORT_FAILED;
        else if (st == OPTRI_OK && job->core_err[i] > config_.max_error_px2)
            st = OPTRI_POINTS3D_T_STATUS_REJECTED;
        job->status[i] = st;
        const bool has_point = st >= 0;
        if (!has_point) {
            for (int c = 0; c < 3; ++c)
                job->xyz[i * 3 + (size_t)c] = NAN;
            if (chk.tracks)
                job->views[i] = 0;
            if (cov) {
                for (int c = 0; c < 9; ++c)
                    job->cov[i * 9 + (size_t)c] = NAN;
                job->sigma[i] = NAN;
            }
        }
        job->err_px2[i] = has_point ? (float)job->core_err[i] : NAN;
    }
}

void Handler::finish(Job *job, int64_t out_seq, int64_t now, std::vector<uint8_t> *out,
                     Outcome *outcome) const
{
    if (job->failed.load()) {
        answer_without_points(job->check, OPTRI_POINTS3D_T_MESSAGE_INTERNAL_ERROR, job->failure,
                              out_seq, job->recv_utime, now, out, outcome);
        return;
    }
    const size_t n = job->n;
    const int32_t lat = latency(job->recv_utime, now);
    if (job->check.tracks) {
        encode_tracks(job->check, job, out_seq, OPTRI_POINTS3D_T_MESSAGE_OK, std::string(), lat,
                      config_.daemon_id, out);
        *outcome = ok_outcome(*job, lat);
        return;
    }
    /* lcm-gen's C type wants a row pointer per point for xyz[n][3]. */
    thread_local std::vector<double *> rows;
    rows.resize(n);
    for (size_t i = 0; i < n; ++i)
        rows[i] = &job->xyz[i * 3];

    optri_points3d_t msg = {};
    fill_header(job->check, out_seq, &msg);
    msg.num_points = (int32_t)n;
    msg.point_id = job->point_id.data();
    msg.xyz = rows.data();
    msg.err_px2 = job->err_px2.data();
    msg.status = job->status.data();
    msg.message_status = OPTRI_POINTS3D_T_MESSAGE_OK;
    msg.latency_us = lat;
    msg.detail = const_cast<char *>("");
    msg.daemon = const_cast<char *>(config_.daemon_id.c_str());
    encode(msg, out);
    *outcome = ok_outcome(*job, lat);
}

void Handler::handle(const Request &req, int64_t out_seq, std::vector<uint8_t> *out,
                     Outcome *outcome) const
{
    Check c;
    check(req, &c);
    if (c.message_status != OPTRI_POINTS3D_T_MESSAGE_OK) {
        answer_without_points(c, 0, std::string(), out_seq, req.recv_utime, now_utime(), out,
                              outcome);
        return;
    }
    Job job;
    if (begin(&job, req, c))
        work(&job, 0, job.n);
    finish(&job, out_seq, now_utime(), out, outcome);
}

} // namespace optrid
