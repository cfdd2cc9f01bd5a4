/*
 * status.hpp -- optrid's counters, and the optri.daemon_status_t made from
 * them.
 *
 * Answers are counted from any thread (a mutex per answer is nothing next to
 * triangulating it); the status is made on the receiving thread.  Memory is
 * fixed: latencies of an interval are kept in a reservoir of
 * kLatencySamples, so the percentiles of a busy interval are those of a
 * uniform sample of it.
 */
#ifndef OPTRID_STATUS_HPP
#define OPTRID_STATUS_HPP

#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "calibration.hpp"
#include "handler.hpp"

namespace optrid
{

constexpr size_t kLatencySamples = 1 << 14;

/* What the status reports about one input channel. */
struct ChannelCounts {
    std::string name;
    int64_t received = 0;
    int64_t gaps = 0; /* -1: not counted (the lumped "(other channels)") */
};

/* Everything else the status needs from the loop. */
struct StatusContext {
    std::string daemon_id;
    std::string input_regex;
    int64_t start_utime = 0;
    int32_t queue_depth = 0;
    int32_t queue_capacity = 0;
    int32_t threads = 0;
    bool exiting = false;
    const std::vector<ChannelCounts> *channels = nullptr;
    const Calibration *calibration = nullptr;
    /* The udpm:// receive socket (0 and -1 without one). */
    int32_t receive_buffer_bytes = 0;
    int64_t kernel_drops = -1;
    /* Other daemons answering channels this one serves: (daemon, channel). */
    const std::vector<std::pair<std::string, std::string>> *overlaps = nullptr;
    std::string input_error; /* a damaged offline log */
};

class Stats
{
  public:
    Stats();

    /* A message arrived on an input channel (receiving thread). */
    void on_received();
    /* An optri answer or status seen on an input channel, not answered. */
    void on_ignored();
    /* A calibration message: accepted, or refused with the reason. */
    void on_calibration(bool accepted, const std::string &error);
    /* An answer was made; published tells whether LCM took it. */
    void on_answer(const Outcome &o, bool published);

    /* Encode a daemon_status_t and start a new interval. */
    void make_status(const StatusContext &ctx, std::vector<uint8_t> *out);

    /* Totals for the exit message. */
    struct Totals {
        int64_t received, published, publish_errors, answered_not_ok, overloaded, points;
    };
    Totals totals() const;

  private:
    mutable std::mutex mutex_;
    int64_t received_ = 0, published_ = 0, publish_errors_ = 0;
    int64_t by_message_status_[8] = {};
    int64_t ignored_ = 0;
    int64_t points_ = 0, points_ok_ = 0, points_flagged_ = 0, points_failed_ = 0;
    int64_t calibration_updates_ = 0, calibration_rejected_ = 0;
    std::string calibration_error_;
    /* The current interval. */
    int64_t interval_start_ = 0;
    int64_t interval_messages_ = 0, interval_points_ = 0;
    int32_t interval_max_latency_ = 0;
    uint64_t interval_latency_count_ = 0;
    std::vector<int32_t> latencies_; /* reservoir, at most kLatencySamples */
    uint64_t rng_ = 0x2545F4914F6CDD1Dull;
};

} // namespace optrid

#endif
