/*
 * loop.cpp -- the receiving thread: online (LCM) or offline (an event log).
 */
#include "loop.hpp"

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <functional>
#include <memory>
#include <mutex>
#include <set>
#include <unordered_map>
#include <vector>

#include <glib.h>
#include <poll.h>
#include <unistd.h>

#include "fleet.hpp"
#include "log_reader.hpp"
#include "optri_points3d_t.h"
#include "priority.hpp"
#include "receive_socket.hpp"
#include "status.hpp"
#include "workers.hpp"

namespace optrid
{

std::string output_channel_for(const std::string &input, const std::string &fixed)
{
    if (!fixed.empty())
        return fixed;
    /* TRIPLETS (keypoint_triplets_t) or TRACKS (keypoint_tracks_t) becomes
     * POINTS. */
    for (const char *word : {"TRIPLETS", "TRACKS"}) {
        const size_t at = input.find(word);
        if (at != std::string::npos)
            return input.substr(0, at) + "POINTS" + input.substr(at + std::strlen(word));
    }
    return input + "_POINTS";
}

bool channel_matches(const std::string &regex, const std::string &channel, std::string *error)
{
    /* Exactly LCM's construction (lcm.c, lcm_subscribe): "^%s$". */
    gchar *anchored = g_strdup_printf("^%s$", regex.c_str());
    GError *gerr = nullptr;
    GRegex *re = g_regex_new(anchored, (GRegexCompileFlags)0, (GRegexMatchFlags)0, &gerr);
    g_free(anchored);
    if (re == nullptr) {
        if (error)
            *error = gerr ? gerr->message : "invalid regular expression";
        if (gerr)
            g_error_free(gerr);
        return false;
    }
    const bool m = g_regex_match(re, channel.c_str(), (GRegexMatchFlags)0, nullptr);
    g_regex_unref(re);
    return m;
}

namespace
{

/* Input channels whose counters are kept one by one; the rest share one
 * entry, so that a publisher inventing channel names cannot grow the
 * daemon.  The shared entry counts no gaps: its messages come from
 * different publishers, whose seq counters cannot be compared. */
constexpr size_t kMaxChannels = 1024;
const char *const kOtherChannels = "(other channels)";

/* A stop request drains what was delivered before it.  The drain ends
 * when LCM's queue and the socket have been empty for kQuietUs, when a
 * message that arrived after the request is reached (LCM's queue is in
 * order of arrival, so everything before it has been taken), or after
 * kDrainLimitUs of traffic that never stops. */
constexpr int64_t kQuietUs = 20000;
constexpr int64_t kDrainLimitUs = 10000000;
/* What then remains in LCM's queue arrived after the request: answered
 * MESSAGE_OVERLOADED (never dropped unseen), for at most this long. */
constexpr int64_t kLateAnswerLimitUs = 1000000;

/* Other daemons' statuses are small; LCM may keep this many unread. */
constexpr int kStatusQueue = 100;

struct ChannelState {
    std::string out_channel;
    int64_t received = 0;
    int64_t gaps = 0;
    int64_t last_seq = 0;
    bool have_seq = false;
    bool lumped = false; /* the shared "(other channels)" entry */
};

class Publisher : public AnswerSink
{
  public:
    Publisher(lcm_t *out, Stats *stats) : out_(out), stats_(stats) {}

    int64_t next_out_seq() override { return seq_.fetch_add(1); }

    void deliver(const std::string &channel, const std::vector<uint8_t> &answer,
                 const Outcome &outcome) override
    {
        int rc;
        {
            std::lock_guard<std::mutex> lock(mutex_);
            rc = lcm_publish(out_, channel.c_str(), answer.data(), (unsigned)answer.size());
        }
        stats_->on_answer(outcome, rc == 0);
    }

    int publish_raw(const std::string &channel, const std::vector<uint8_t> &bytes)
    {
        std::lock_guard<std::mutex> lock(mutex_);
        return lcm_publish(out_, channel.c_str(), bytes.data(), (unsigned)bytes.size());
    }

  private:
    lcm_t *out_;
    Stats *stats_;
    std::mutex mutex_; /* lcm_publish of the file provider is not thread-safe */
    std::atomic<int64_t> seq_{0};
};

/* Which channels --input matches, with the regex compiled once and the
 * answers of the first kMaxChannels names remembered (the offline reader
 * asks for every event; LCM itself does the matching online). */
class ChannelFilter
{
  public:
    explicit ChannelFilter(const std::string &regex)
    {
        gchar *anchored = g_strdup_printf("^%s$", regex.c_str());
        re_ = g_regex_new(anchored, (GRegexCompileFlags)0, (GRegexMatchFlags)0, nullptr);
        g_free(anchored);
    }
    ~ChannelFilter()
    {
        if (re_)
            g_regex_unref(re_);
    }
    ChannelFilter(const ChannelFilter &) = delete;
    ChannelFilter &operator=(const ChannelFilter &) = delete;

    bool matches(const std::string &channel)
    {
        auto it = known_.find(channel);
        if (it != known_.end())
            return it->second;
        const bool m = re_ && g_regex_match(re_, channel.c_str(), (GRegexMatchFlags)0, nullptr);
        if (known_.size() < kMaxChannels)
            known_[channel] = m;
        return m;
    }

  private:
    GRegex *re_ = nullptr;
    std::unordered_map<std::string, bool> known_;
};

/* The priorities the workers take, set before they start. */
ThreadPriorities start_priorities(const LoopConfig &config)
{
    ThreadPriorities p;
    if (config.set_priorities) {
        p = raise_receiving_thread();
        if (config.verbose)
            std::fprintf(stderr, "optrid: %s\n", p.description.c_str());
    }
    return p;
}

class Daemon
{
  public:
    Daemon(const LoopConfig &config, const HandlerConfig &handler_config,
           std::shared_ptr<const Calibration> calibration, lcm_t *in, lcm_t *out)
        : config_(config), in_(in), priorities_(start_priorities(config)), cache_(4096),
          handler_(handler_config, &cache_), publisher_(out, &stats_),
          calibration_(std::move(calibration)),
          pool_(handler_, &publisher_, config.threads, config.queue_capacity,
                worker_start(config, priorities_)),
          fleet_(config.daemon_id), start_utime_(now_utime())
    {
    }

    int run(int stop_fd);

    static void on_input_cb(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
    {
        static_cast<Daemon *>(user)->on_input(static_cast<const uint8_t *>(rbuf->data),
                                              rbuf->data_size, rbuf->recv_utime, channel);
    }
    static void on_calibration_cb(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
    {
        static_cast<Daemon *>(user)->on_calibration(static_cast<const uint8_t *>(rbuf->data),
                                                    rbuf->data_size, channel);
    }
    static void on_status_cb(const lcm_recv_buf_t *rbuf, const char *, void *user)
    {
        static_cast<Daemon *>(user)->on_status(static_cast<const uint8_t *>(rbuf->data),
                                               rbuf->data_size);
    }

  private:
    static std::function<void()> worker_start(const LoopConfig &config, const ThreadPriorities &p)
    {
        if (!config.set_priorities)
            return {};
        return [p] { lower_worker_thread(p); };
    }

    int receive(int stop_fd, int64_t period_us, int64_t *next_status);
    void drain(int stop_fd, int lcm_fd);
    int read_log(int stop_fd, int64_t period_us, int64_t *next_status);
    void report_damage(const LogReader &log, size_t *reported);
    void on_input(const uint8_t *data, size_t size, int64_t recv_utime, const char *channel);
    void on_calibration(const uint8_t *data, size_t size, const char *channel);
    void on_status(const uint8_t *data, size_t size);
    ChannelState &channel_state(const std::string &name);
    void count_seq(ChannelState &ch, int64_t seq);
    void answer_now(const Check &c, int8_t status, const std::string &why, int64_t recv_utime,
                    const std::string &out_channel);
    void publish_status(bool exiting);
    void reject_calibration(const std::string &channel, const std::string &why);

    const LoopConfig config_;
    lcm_t *in_;
    const ThreadPriorities priorities_;
    CoreRigCache cache_;
    Handler handler_;
    Stats stats_;
    Publisher publisher_;
    std::shared_ptr<const Calibration> calibration_;
    WorkerPool pool_;
    std::unordered_map<std::string, ChannelState> channels_;
    std::vector<uint8_t> answer_; /* reused by the receiving thread */
    ReceiveSocket socket_;
    Fleet fleet_;
    std::vector<std::pair<std::string, std::string>> overlaps_;
    std::string input_error_;
    /* Set by a second stop request, and for what arrives after a stop:
     * every message is answered MESSAGE_OVERLOADED at once. */
    bool shutting_down_ = false;
    std::string shutting_down_why_;
    /* The receipt time of the newest message taken from LCM. */
    int64_t last_recv_utime_ = 0;
    const int64_t start_utime_;
};

ChannelState &Daemon::channel_state(const std::string &name)
{
    auto it = channels_.find(name);
    if (it != channels_.end())
        return it->second;
    if (channels_.size() >= kMaxChannels) {
        ChannelState &other = channels_[kOtherChannels];
        other.lumped = true;
        return other;
    }
    ChannelState &st = channels_[name];
    st.out_channel = output_channel_for(name, config_.output_channel);
    /* Never answer onto the calibration or the status channel: every
     * daemon reads those, and answers there would hide real updates. */
    while (st.out_channel == config_.calibration_channel ||
           st.out_channel == config_.status_channel)
        st.out_channel += "_POINTS";
    std::string err;
    if (config_.verbose && channel_matches(config_.input_regex, st.out_channel, &err)) {
        std::fprintf(stderr,
                     "optrid: warning: answers to %s go to %s, which --input also matches; "
                     "they are recognised and not answered\n",
                     name.c_str(), st.out_channel.c_str());
    }
    return st;
}

void Daemon::count_seq(ChannelState &ch, int64_t seq)
{
    if (ch.lumped)
        return;
    if (ch.have_seq && seq > ch.last_seq) {
        /* Unsigned: a hostile seq must not overflow the count. */
        const uint64_t missing = (uint64_t)seq - (uint64_t)ch.last_seq - 1;
        ch.gaps =
            missing > (uint64_t)(INT64_MAX - ch.gaps) ? INT64_MAX : ch.gaps + (int64_t)missing;
    }
    /* A seq that goes back (the publisher restarted) starts over. */
    ch.last_seq = seq;
    ch.have_seq = true;
}

void Daemon::answer_now(const Check &c, int8_t status, const std::string &why, int64_t recv_utime,
                        const std::string &out_channel)
{
    Outcome o;
    handler_.answer_without_points(c, status, why, publisher_.next_out_seq(), recv_utime,
                                   now_utime(), &answer_, &o);
    publisher_.deliver(out_channel, answer_, o);
}

void Daemon::on_input(const uint8_t *data, size_t size, int64_t recv_utime, const char *channel_c)
{
    const std::string channel(channel_c);
    /* A regex such as ".*" also matches these; they are served elsewhere. */
    if (channel == config_.calibration_channel || channel == config_.status_channel)
        return;
    int64_t fp;
    if (wire_fingerprint(data, size, &fp) &&
        (fp == fingerprint_points3d() || fp == fingerprint_track_points() ||
         fp == fingerprint_daemon_status())) {
        stats_.on_ignored();
        return;
    }
    stats_.on_received();
    last_recv_utime_ = recv_utime;
    ChannelState &ch = channel_state(channel);
    ch.received++;
    /* The shared entry's output channel is not the message's own. */
    const std::string out_channel =
        ch.lumped ? output_channel_for(channel, config_.output_channel) : ch.out_channel;
    try {
        Request req{data, size, recv_utime, calibration_};
        Check c;
        handler_.check(req, &c);
        if (c.header == HeaderState::decoded)
            count_seq(ch, c.view.seq);
        if (c.message_status != OPTRI_POINTS3D_T_MESSAGE_OK) {
            answer_now(c, 0, std::string(), recv_utime, out_channel);
            return;
        }
        if (shutting_down_) {
            answer_now(c, OPTRI_POINTS3D_T_MESSAGE_OVERLOADED, shutting_down_why_, recv_utime,
                       out_channel);
            return;
        }
        std::unique_ptr<Item> item = pool_.acquire();
        item->bytes.assign(data, data + size);
        item->recv_utime = recv_utime;
        item->calibration = calibration_;
        item->out_channel = out_channel;
        if (config_.offline) {
            pool_.push_wait(std::move(item));
        } else if (!pool_.try_push(item)) {
            pool_.release(std::move(item));
            answer_now(c, OPTRI_POINTS3D_T_MESSAGE_OVERLOADED,
                       "the work queue is full (" + std::to_string(pool_.capacity()) +
                           " messages): not triangulated",
                       recv_utime, out_channel);
        }
    } catch (const std::exception &e) {
        /* Out of memory copying the message: still one answer, made from
         * nothing of the message (it may not even be decodable). */
        try {
            Check none;
            answer_now(none, OPTRI_POINTS3D_T_MESSAGE_INTERNAL_ERROR,
                       std::string("could not queue the message: ") + e.what(), recv_utime,
                       out_channel);
        } catch (const std::exception &) {
            std::fprintf(stderr, "optrid: out of memory: a message on %s went unanswered\n",
                         channel.c_str());
        }
    }
}

void Daemon::reject_calibration(const std::string &channel, const std::string &why)
{
    stats_.on_calibration(false, why);
    std::fprintf(stderr, "optrid: calibration on %s refused (the old one stays): %s\n",
                 channel.c_str(), why.c_str());
}

void Daemon::on_calibration(const uint8_t *data, size_t size, const char *channel_c)
{
    const std::string channel(channel_c);
    try {
        RigCalibrationFields fields;
        std::string why;
        if (!parse_rig_calibration(data, size, calibration_limits(), &fields, &why)) {
            reject_calibration(channel, why);
            return;
        }
        std::shared_ptr<const Rig> rig;
        if (!rig_from_message(fields, &rig, &why)) {
            reject_calibration(channel, why);
            return;
        }
        auto it = calibration_->find(rig->name);
        if (it != calibration_->end()) {
            bool repeat = false;
            if (!check_update(*it->second, *rig, &repeat, &why)) {
                reject_calibration(channel, why);
                return;
            }
            if (repeat) {
                /* Nothing changes, and the cached core rigs stay valid. */
                stats_.on_calibration(true, std::string());
                return;
            }
        }
        if (it == calibration_->end() && calibration_->size() >= kMaxRigs) {
            reject_calibration(channel, "rig \"" + rig->name + "\" would be rig number " +
                                            std::to_string(calibration_->size() + 1) +
                                            "; at most " + std::to_string(kMaxRigs));
            return;
        }
        auto next = std::make_shared<Calibration>(*calibration_);
        (*next)[rig->name] = rig;
        calibration_ = std::move(next);
        stats_.on_calibration(true, std::string());
        if (config_.verbose)
            std::fprintf(
                stderr, "optrid: rig \"%s\": calibration version %lld (%zu cameras) from %s\n",
                rig->name.c_str(), (long long)rig->version, rig->cameras.size(), channel.c_str());
    } catch (const std::exception &e) {
        reject_calibration(channel, std::string("could not apply it: ") + e.what());
    }
}

void Daemon::on_status(const uint8_t *data, size_t size)
{
    StatusSummary s;
    std::string why;
    if (parse_status_summary(data, size, Fleet::kMaxChannels, &s, &why))
        fleet_.on_status(s, now_utime());
}

void Daemon::publish_status(bool exiting)
{
    std::vector<ChannelCounts> channels;
    std::set<std::string> own;
    channels.reserve(channels_.size());
    for (const auto &kv : channels_) {
        channels.push_back(ChannelCounts{kv.first, kv.second.received,
                                         kv.second.lumped ? -1 : kv.second.gaps});
        if (!kv.second.lumped)
            own.insert(kv.first);
    }
    std::vector<Overlap> fresh;
    overlaps_.clear();
    for (const Overlap &o : fleet_.overlaps(own, now_utime(), &fresh))
        overlaps_.emplace_back(o.daemon, o.channel);
    for (const Overlap &o : fresh)
        std::fprintf(stderr,
                     "optrid: warning: daemon %s also answers %s, which this daemon (%s) serves: "
                     "every message there is answered twice (make the --input regexes "
                     "disjoint)\n",
                     o.daemon.c_str(), o.channel.c_str(), config_.daemon_id.c_str());
    StatusContext ctx;
    ctx.daemon_id = config_.daemon_id;
    ctx.input_regex = config_.input_regex;
    ctx.start_utime = start_utime_;
    ctx.queue_depth = (int32_t)pool_.depth();
    ctx.queue_capacity = (int32_t)pool_.capacity();
    ctx.threads = pool_.threads();
    ctx.exiting = exiting;
    ctx.channels = &channels;
    ctx.calibration = calibration_.get();
    SocketCounters sc;
    if (socket_.counters(&sc)) {
        ctx.receive_buffer_bytes = socket_.granted_bytes();
        ctx.kernel_drops = sc.drops;
    }
    ctx.overlaps = &overlaps_;
    ctx.input_error = input_error_;
    std::vector<uint8_t> bytes;
    stats_.make_status(ctx, &bytes);
    if (publisher_.publish_raw(config_.status_channel, bytes) != 0)
        std::fprintf(stderr, "optrid: could not publish the status on %s\n",
                     config_.status_channel.c_str());
}

/* A byte from the stop pipe, if one is there. */
bool stop_requested(int fd, int timeout_ms)
{
    struct pollfd p = {fd, POLLIN, 0};
    int r = poll(&p, 1, timeout_ms);
    if (r <= 0 || !(p.revents & (POLLIN | POLLHUP)))
        return false;
    char c;
    ssize_t got = read(fd, &c, 1);
    (void)got;
    return true;
}

bool readable(int fd, int timeout_ms)
{
    struct pollfd p = {fd, POLLIN, 0};
    return poll(&p, 1, timeout_ms) > 0 && (p.revents & (POLLIN | POLLHUP | POLLERR));
}

/* The stop request's drain (see kQuietUs). */
void Daemon::drain(int stop_fd, int lcm_fd)
{
    const int64_t stop_utime = now_utime();
    int64_t quiet_since = stop_utime;
    int64_t taken = 0;
    const char *why = "LCM's queue and the socket are empty";
    for (;;) {
        if (!shutting_down_ && stop_requested(stop_fd, 0)) {
            shutting_down_ = true;
            shutting_down_why_ = "optrid is shutting down (a second stop request): not "
                                 "triangulated";
            pool_.abandon_queued(shutting_down_why_);
        }
        if (readable(lcm_fd, 5)) {
            if (lcm_handle(in_) != 0)
                break;
            taken++;
            quiet_since = now_utime();
            if (last_recv_utime_ > stop_utime) {
                why = "a message that arrived after the stop request was reached";
                break;
            }
        } else {
            SocketCounters sc;
            const bool unread = socket_.counters(&sc) && sc.rx_queue_bytes > 0;
            if (unread)
                quiet_since = now_utime();
            else if (now_utime() - quiet_since >= kQuietUs)
                break;
        }
        if (now_utime() - stop_utime > kDrainLimitUs) {
            why = "traffic did not stop";
            break;
        }
    }
    /* What LCM already holds arrived after the request: answered at once. */
    shutting_down_ = true;
    if (shutting_down_why_.empty())
        shutting_down_why_ = "optrid is shutting down: received after the stop request, not "
                             "triangulated";
    const int64_t late_start = now_utime();
    int64_t late = 0;
    while (now_utime() - late_start < kLateAnswerLimitUs && readable(lcm_fd, 0) &&
           lcm_handle(in_) == 0)
        late++;
    SocketCounters sc;
    const bool unread = socket_.counters(&sc) && sc.rx_queue_bytes > 0;
    if (config_.verbose || unread)
        std::fprintf(stderr,
                     "optrid: drained %lld message%s after the stop request (%s)%s%s\n",
                     (long long)taken, taken == 1 ? "" : "s", why,
                     late ? (", then answered " + std::to_string(late) +
                             " that arrived later MESSAGE_OVERLOADED")
                                .c_str()
                          : "",
                     unread ? ("; " + std::to_string(sc.rx_queue_bytes) +
                               " bytes that arrived later are left unread in the socket")
                                  .c_str()
                            : "");
}

/* The receiving loop proper (online); returns kExitOk or kExitLcmFailed. */
int Daemon::receive(int stop_fd, int64_t period_us, int64_t *next_status)
{
    lcm_subscription_t *sub_in = nullptr;
    {
        /* udpm starts its reader thread here. */
        std::unique_ptr<ReaderCreation> reader;
        if (config_.set_priorities)
            reader.reset(new ReaderCreation());
        sub_in = lcm_subscribe(in_, config_.input_regex.c_str(), &Daemon::on_input_cb, this);
        if (reader && config_.verbose)
            std::fprintf(stderr, "optrid: %s\n", reader->describe().c_str());
    }
    lcm_subscription_t *sub_cal =
        lcm_subscribe(in_, config_.calibration_channel.c_str(), &Daemon::on_calibration_cb, this);
    lcm_subscription_t *sub_status =
        lcm_subscribe(in_, config_.status_channel.c_str(), &Daemon::on_status_cb, this);
    if (sub_in == nullptr || sub_cal == nullptr || sub_status == nullptr) {
        std::fprintf(stderr, "optrid: LCM refused the subscriptions\n");
        return kExitLcmFailed;
    }
    /* Unbounded: LCM's queue drops without a word when it is full. */
    lcm_subscription_set_queue_capacity(sub_in, 0);
    lcm_subscription_set_queue_capacity(sub_cal, 0);
    lcm_subscription_set_queue_capacity(sub_status, kStatusQueue);
    if (config_.receive_port >= 0) {
        if (socket_.find(config_.receive_port))
            socket_.force(config_.receive_buffer_asked);
        if (config_.verbose || !socket_.found())
            std::fprintf(stderr, "optrid: %s\n",
                         socket_.describe(config_.receive_buffer_asked).c_str());
    }

    const int lcm_fd = lcm_get_fileno(in_);
    int rc = kExitOk;
    const char *why = "stop requested";
    for (;;) {
        int64_t wait_us = *next_status - now_utime();
        int timeout_ms = wait_us <= 0 ? 0 : (int)std::min<int64_t>(wait_us / 1000 + 1, 1000);
        struct pollfd fds[2] = {{lcm_fd, POLLIN, 0}, {stop_fd, POLLIN, 0}};
        int r = poll(fds, 2, timeout_ms);
        if (r < 0 && errno != EINTR) {
            std::fprintf(stderr, "optrid: poll: %s\n", std::strerror(errno));
            why = "poll failed";
            rc = kExitLcmFailed;
            break;
        }
        if (r > 0 && (fds[1].revents & (POLLIN | POLLHUP))) {
            char c;
            ssize_t got = read(stop_fd, &c, 1);
            (void)got;
            break;
        }
        if (r > 0 && (fds[0].revents & (POLLIN | POLLHUP | POLLERR))) {
            if (lcm_handle(in_) != 0) {
                std::fprintf(stderr, "optrid: lcm_handle failed: LCM stopped receiving\n");
                rc = kExitLcmFailed;
                why = "LCM failed";
                break;
            }
        }
        if (now_utime() >= *next_status) {
            publish_status(false);
            *next_status += period_us;
            if (*next_status < now_utime())
                *next_status = now_utime() + period_us;
        }
    }
    if (config_.verbose)
        std::fprintf(stderr, "optrid: %s\n", why);
    /* Our own statuses would look like traffic to the drain. */
    lcm_unsubscribe(in_, sub_status);
    if (rc == kExitOk)
        drain(stop_fd, lcm_fd);
    lcm_unsubscribe(in_, sub_in);
    lcm_unsubscribe(in_, sub_cal);
    return rc;
}

void Daemon::report_damage(const LogReader &log, size_t *reported)
{
    const Stats::Totals t = stats_.totals();
    for (; *reported < log.damages().size(); ++*reported) {
        const LogDamage &d = log.damages()[*reported];
        const std::string where =
            "damaged at byte " + std::to_string(d.offset) + " (after " +
            std::to_string(d.events_before) + " whole events, " + std::to_string(t.received) +
            " messages received and answered or queued): " + d.what +
            (d.resumed_at >= 0 ? "; skipped " + std::to_string(d.resumed_at - d.offset) +
                                     " bytes to the next whole event, at byte " +
                                     std::to_string(d.resumed_at)
                               : "; nothing after it can be read");
        std::fprintf(stderr, "optrid: input log %s: %s\n", config_.offline_log.c_str(),
                     where.c_str());
        if (input_error_.empty())
            input_error_ = config_.offline_log + ": " + where;
    }
}

/* The offline input; returns kExitOk or kExitLogDamaged. */
int Daemon::read_log(int stop_fd, int64_t period_us, int64_t *next_status)
{
    LogReader log;
    std::string error;
    if (!log.open(config_.offline_log, &error)) {
        std::fprintf(stderr, "optrid: input log %s\n", error.c_str());
        input_error_ = error;
        return kExitLogDamaged;
    }
    ChannelFilter inputs(config_.input_regex);
    LogEvent ev;
    size_t reported = 0;
    int64_t first_ts = INT64_MIN;
    const int64_t t0 = now_utime();
    bool stopped = false;
    while (log.next(&ev)) {
        report_damage(log, &reported);
        if (stop_requested(stop_fd, 0)) {
            stopped = true;
            break;
        }
        if (config_.offline_start_timestamp > 0 && ev.timestamp < config_.offline_start_timestamp)
            continue;
        if (config_.offline_speed > 0) {
            if (first_ts == INT64_MIN)
                first_ts = ev.timestamp;
            const int64_t due =
                t0 + (int64_t)((double)(ev.timestamp - first_ts) / config_.offline_speed);
            const int64_t wait_us = due - now_utime();
            if (wait_us > 0 && stop_requested(stop_fd, (int)std::min<int64_t>(wait_us / 1000, 60000))) {
                stopped = true;
                break;
            }
        }
        /* Latency in a log's answers is the time in optrid, from reading. */
        const int64_t recv = now_utime();
        if (ev.channel == config_.calibration_channel)
            on_calibration(ev.data.data(), ev.data.size(), ev.channel.c_str());
        else if (ev.channel != config_.status_channel && inputs.matches(ev.channel))
            on_input(ev.data.data(), ev.data.size(), recv, ev.channel.c_str());
        if (now_utime() >= *next_status) {
            publish_status(false);
            *next_status = now_utime() + period_us;
        }
    }
    report_damage(log, &reported);
    if (stopped) {
        std::fprintf(stderr,
                     "optrid: stop requested: the input log was read to byte %lld of %lld "
                     "(%lld events); the rest is not answered\n",
                     (long long)log.offset(), (long long)log.size(), (long long)log.events());
    } else if (config_.verbose) {
        std::fprintf(stderr, "optrid: end of the input log (%lld events, %lld bytes)\n",
                     (long long)log.events(), (long long)log.size());
    }
    if (log.damage_count() == 0)
        return kExitOk;
    std::fprintf(stderr,
                 "optrid: input log %s is damaged in %lld place%s (named above); the %lld whole "
                 "events it holds were read\n",
                 config_.offline_log.c_str(), (long long)log.damage_count(),
                 log.damage_count() == 1 ? "" : "s", (long long)log.events());
    return kExitLogDamaged;
}

int Daemon::run(int stop_fd)
{
    const int64_t period_us = std::max<int64_t>((int64_t)(config_.status_period_s * 1e6), 1000);
    int64_t next_status = now_utime() + period_us;
    int rc = kExitOk;
    if (config_.offline)
        rc = read_log(stop_fd, period_us, &next_status);
    else if (in_ != nullptr)
        rc = receive(stop_fd, period_us, &next_status);
    const size_t queued = pool_.depth();
    if (config_.verbose)
        std::fprintf(stderr, "optrid: finishing %zu queued message%s\n", queued,
                     queued == 1 ? "" : "s");
    bool abandoned = false;
    while (!pool_.wait_idle(100)) {
        if (!abandoned && stop_requested(stop_fd, 0)) {
            pool_.abandon_queued("optrid is shutting down: not triangulated");
            abandoned = true;
            if (config_.verbose)
                std::fprintf(stderr, "optrid: another stop request: answering the queue "
                                     "overloaded\n");
        }
        if (now_utime() >= next_status) {
            publish_status(false);
            next_status = now_utime() + period_us;
        }
    }
    pool_.shutdown();
    publish_status(true);
    if (config_.verbose) {
        Stats::Totals t = stats_.totals();
        SocketCounters sc;
        const bool counted = socket_.counters(&sc);
        std::fprintf(stderr,
                     "optrid: received %lld, answered %lld (%lld not ok, %lld overloaded), "
                     "%lld points; %lld answers LCM could not send%s\n",
                     (long long)t.received, (long long)(t.published + t.publish_errors),
                     (long long)t.answered_not_ok, (long long)t.overloaded, (long long)t.points,
                     (long long)t.publish_errors,
                     counted ? ("; the kernel dropped " + std::to_string(sc.drops) +
                                " datagrams on the socket")
                                   .c_str()
                             : "");
    }
    return rc;
}

} // namespace

int run_loop(const LoopConfig &config, const HandlerConfig &handler_config,
             std::shared_ptr<const Calibration> calibration, lcm_t *in, lcm_t *out, int stop_fd)
{
    Daemon d(config, handler_config, std::move(calibration), in, out);
    return d.run(stop_fd);
}

} // namespace optrid
