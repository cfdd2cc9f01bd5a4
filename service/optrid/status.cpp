/*
 * status.cpp -- counters and daemon_status_t.
 */
#include "status.hpp"

#include <algorithm>

#include "optri_daemon_status_t.h"
#include "optri_points3d_t.h"

namespace optrid
{

Stats::Stats() : interval_start_(now_utime())
{
    latencies_.reserve(kLatencySamples);
}

void Stats::on_received()
{
    std::lock_guard<std::mutex> lock(mutex_);
    received_++;
}

void Stats::on_ignored()
{
    std::lock_guard<std::mutex> lock(mutex_);
    ignored_++;
}

void Stats::on_calibration(bool accepted, const std::string &error)
{
    std::lock_guard<std::mutex> lock(mutex_);
    if (accepted) {
        calibration_updates_++;
    } else {
        calibration_rejected_++;
        calibration_error_ = error;
    }
}

void Stats::on_answer(const Outcome &o, bool published)
{
    std::lock_guard<std::mutex> lock(mutex_);
    if (published)
        published_++;
    else
        publish_errors_++;
    if (o.message_status >= 0 && o.message_status < 8)
        by_message_status_[o.message_status]++;
    points_ += o.num_points;
    points_ok_ += o.points_ok;
    points_flagged_ += o.points_flagged;
    points_failed_ += o.points_failed;
    interval_messages_++;
    interval_points_ += o.num_points;
    interval_max_latency_ = std::max(interval_max_latency_, o.latency_us);
    /* Reservoir sampling (Vitter's algorithm R): every latency of the
     * interval is kept with the same probability. */
    interval_latency_count_++;
    if (latencies_.size() < kLatencySamples) {
        latencies_.push_back(o.latency_us);
    } else {
        rng_ ^= rng_ << 13;
        rng_ ^= rng_ >> 7;
        rng_ ^= rng_ << 17;
        uint64_t j = rng_ % interval_latency_count_;
        if (j < kLatencySamples)
            latencies_[j] = o.latency_us;
    }
}

Stats::Totals Stats::totals() const
{
    std::lock_guard<std::mutex> lock(mutex_);
    int64_t not_ok = 0;
    for (int s = 1; s < 8; ++s)
        not_ok += by_message_status_[s];
    return Totals{received_,
                  published_,
                  publish_errors_,
                  not_ok,
                  by_message_status_[OPTRI_POINTS3D_T_MESSAGE_OVERLOADED],
                  points_};
}

namespace
{

int32_t percentile(std::vector<int32_t> &v, double q)
{
    if (v.empty())
        return 0;
    size_t k = (size_t)(q * (double)(v.size() - 1) + 0.5);
    std::nth_element(v.begin(), v.begin() + (long)k, v.end());
    return v[k];
}

} // namespace

void Stats::make_status(const StatusContext &ctx, std::vector<uint8_t> *out)
{
    const int64_t now = now_utime();
    std::vector<char *> channel_names, rig_names, overlap_daemons, overlap_channels;
    std::vector<int64_t> channel_received, channel_gaps, versions;
    if (ctx.channels)
        for (const ChannelCounts &c : *ctx.channels) {
            channel_names.push_back(const_cast<char *>(c.name.c_str()));
            channel_received.push_back(c.received);
            channel_gaps.push_back(c.gaps);
        }
    if (ctx.overlaps)
        for (const auto &o : *ctx.overlaps) {
            overlap_daemons.push_back(const_cast<char *>(o.first.c_str()));
            overlap_channels.push_back(const_cast<char *>(o.second.c_str()));
        }
    if (ctx.calibration)
        for (const auto &kv : *ctx.calibration) {
            rig_names.push_back(const_cast<char *>(kv.first.c_str()));
            versions.push_back(kv.second->version);
        }

    std::lock_guard<std::mutex> lock(mutex_);
    optri_daemon_status_t s = {};
    s.utime = now;
    s.daemon = const_cast<char *>(ctx.daemon_id.c_str());
    s.input_regex = const_cast<char *>(ctx.input_regex.c_str());
    s.uptime_us = now - ctx.start_utime;
    s.exiting = ctx.exiting ? 1 : 0;
    s.received = received_;
    s.published = published_;
    s.publish_errors = publish_errors_;
    s.malformed = by_message_status_[OPTRI_POINTS3D_T_MESSAGE_MALFORMED];
    s.unknown_rig = by_message_status_[OPTRI_POINTS3D_T_MESSAGE_UNKNOWN_RIG];
    s.bad_camera = by_message_status_[OPTRI_POINTS3D_T_MESSAGE_BAD_CAMERA];
    s.too_many_points = by_message_status_[OPTRI_POINTS3D_T_MESSAGE_TOO_MANY_POINTS];
    s.overloaded = by_message_status_[OPTRI_POINTS3D_T_MESSAGE_OVERLOADED];
    s.internal_errors = by_message_status_[OPTRI_POINTS3D_T_MESSAGE_INTERNAL_ERROR];
    s.ignored = ignored_;
    s.points = points_;
    s.points_ok = points_ok_;
    s.points_flagged = points_flagged_;
    s.points_failed = points_failed_;
    s.interval_us = std::max<int64_t>(now - interval_start_, 1);
    s.messages_per_second = (double)interval_messages_ * 1e6 / (double)s.interval_us;
    s.points_per_second = (double)interval_points_ * 1e6 / (double)s.interval_us;
    s.latency_p50_us = percentile(latencies_, 0.50);
    s.latency_p99_us = percentile(latencies_, 0.99);
    s.latency_max_us = interval_max_latency_;
    s.queue_depth = ctx.queue_depth;
    s.queue_capacity = ctx.queue_capacity;
    s.threads = ctx.threads;
    s.num_channels = (int32_t)channel_names.size();
    s.channel = channel_names.data();
    s.channel_received = channel_received.data();
    s.channel_gaps = channel_gaps.data();
    s.num_rigs = (int32_t)rig_names.size();
    s.rig = rig_names.data();
    s.calibration_version = versions.data();
    s.calibration_updates = calibration_updates_;
    s.calibration_rejected = calibration_rejected_;
    s.calibration_error = const_cast<char *>(calibration_error_.c_str());
    s.receive_buffer_bytes = ctx.receive_buffer_bytes;
    s.kernel_drops = ctx.kernel_drops;
    s.num_overlaps = (int32_t)overlap_daemons.size();
    s.overlap_daemon = overlap_daemons.data();
    s.overlap_channel = overlap_channels.data();
    s.input_error = const_cast<char *>(ctx.input_error.c_str());

    int size = optri_daemon_status_t_encoded_size(&s);
    out->resize((size_t)size);
    optri_daemon_status_t_encode(out->data(), 0, size, &s);

    interval_start_ = now;
    interval_messages_ = interval_points_ = 0;
    interval_max_latency_ = 0;
    interval_latency_count_ = 0;
    latencies_.clear();
}

} // namespace optrid
