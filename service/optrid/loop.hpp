/*
 * loop.hpp -- optrid's receiving thread: LCM's file descriptor and the
 * stop pipe in one poll() (offline: the log read event by event, the stop
 * pipe polled between events), the calibration and status channels, the
 * status publisher, and the hand-over of good messages to the workers.
 *
 * Every message on an input channel gets exactly one answer:
 *   - one that check() refuses, or that finds the queue full, is answered
 *     here at once (it costs microseconds and never waits for a worker);
 *   - the others are answered by the worker that finishes them.
 * Messages of optrid's own answer and status types that arrive on an input
 * channel (a regex that also matches the output) are counted as `ignored`
 * and not answered: answering answers would loop.
 *
 * Nothing received is lost without being counted.  LCM's queue between its
 * socket reader and this thread is unbounded (a bounded one drops without a
 * word when this thread falls behind; this thread only copies or answers
 * at once, so it catches up); the kernel's drops on the socket are read
 * from /proc/net/udp (receive_socket.hpp) and published; the receiving
 * threads run at a higher priority than the workers (priority.hpp).
 *
 * The run ends when the stop pipe becomes readable (SIGINT, SIGTERM) or,
 * offline, at the end of the log.  A stop drains first: what LCM's queue
 * and the socket hold of what was delivered before the stop is received
 * and answered as usual, what arrived after it and is already in LCM's
 * queue is answered MESSAGE_OVERLOADED; then what was received is finished
 * and published, a last status (exiting = 1) goes out, and run_loop()
 * returns.  A second stop request answers everything still queued or
 * arriving MESSAGE_OVERLOADED.
 *
 * Other daemons' statuses on the status channel tell which of them answer
 * channels this daemon also serves (fleet.hpp): warned about on stderr and
 * listed in the status.
 */
#ifndef OPTRID_LOOP_HPP
#define OPTRID_LOOP_HPP

#include <cstdint>
#include <memory>
#include <string>

#include <lcm/lcm.h>

#include "calibration.hpp"
#include "handler.hpp"

namespace optrid
{

struct LoopConfig {
    std::string input_regex = "OPTRI_(TRIPLETS|TRACKS).*";
    std::string output_channel; /* empty: derived from each input channel */
    std::string calibration_channel = "OPTRI_CALIBRATION";
    std::string status_channel = "OPTRI_STATUS";
    int threads = 1;
    size_t queue_capacity = 64;
    /* Offline input: this LCM event log, read by optrid's own reader
     * (log_reader.hpp) instead of the `in` instance; the queue waits for
     * room instead of answering overloaded, and the run ends at the end of
     * the log.  speed > 0 paces the events at that multiple of their
     * recorded rate; events before start_timestamp (> 0) are skipped. */
    bool offline = false;
    std::string offline_log;
    double offline_speed = 0.0;
    int64_t offline_start_timestamp = -1;
    /* The udpm:// input's port (-1: another provider) and the receive
     * buffer asked for it, for the socket's report and its drop counter. */
    int receive_port = -1;
    int receive_buffer_asked = 0;
    /* Raise the receiving thread and lower the workers (priority.hpp); the
     * daemon's main() sets it, tests that run the loop on a thread of their
     * own do not. */
    bool set_priorities = false;
    double status_period_s = 1.0;
    std::string daemon_id; /* "host:pid" */
    /* Progress and calibration changes on stderr. */
    bool verbose = true;
};

/* The output channel of an input channel: `fixed` when given, else the
 * input with its first "TRIPLETS" replaced by "POINTS", else the input with
 * "_POINTS" appended. */
std::string output_channel_for(const std::string &input, const std::string &fixed);

/* Whether channel matches regex the way LCM matches subscriptions (the
 * whole name, GLib's PCRE syntax).  false for a regex that does not
 * compile; *error then says why. */
bool channel_matches(const std::string &regex, const std::string &channel, std::string *error);

/* run_loop()'s exit codes (main() passes them on). */
constexpr int kExitOk = 0;
constexpr int kExitLcmFailed = 1;
constexpr int kExitLogDamaged = 3;

/*
 * Serve until stop_fd is readable or the offline input ends.
 *
 * @param in, out   LCM instances (the same one for a single URL); `in` is
 *                  not used offline (config.offline_log is read instead).
 * @param stop_fd   read end of the stop pipe: each byte is one stop request.
 * @return kExitOk after a clean stop or the end of a whole log;
 *         kExitLcmFailed when LCM failed (the message says how);
 *         kExitLogDamaged when the offline log was damaged (every place is
 *         named on stderr, by byte offset; what could be read was answered).
 */
int run_loop(const LoopConfig &config, const HandlerConfig &handler_config,
             std::shared_ptr<const Calibration> calibration, lcm_t *in, lcm_t *out, int stop_fd);

} // namespace optrid

#endif
