/*
 * optri-replay -- replay track files to optrid as keypoint_triplets_t
 * messages, collect the answers, report and save the 3-D points.
 *
 *   optri-replay --rig house --tracks 0,1,2=t012.txt --tracks 1,2,3=t123.txt \
 *                [--rate 30] [--loops 5] [--ply points.ply] [--csv points.csv]
 *
 * Track files are the `optri triangulate` input format with three views per
 * line (x y per view, in the order of the cameras given).  Each file is sent
 * in messages of up to --points tracks, at --rate messages per second, with
 * at most --window of them waiting for an answer (so a replay measures
 * optrid instead of flooding it).  Progress goes to stderr once a second;
 * the summary to stdout.  With --no-answers the messages are only published
 * (into a file:// log for optrid's offline mode, say) and with
 * --answers-only the answers are only collected (from optrid's output log).
 */
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <getopt.h>
#include <poll.h>
#include <unistd.h>

#include <lcm/lcm.h>

#include "answers.hpp"
#include "handler.hpp"
#include "loop.hpp"
#include "numbers.hpp"
#include "tracks.hpp"

using namespace optri_replay;

namespace
{

struct Args {
    std::string rig, channel, answer_channel, lcm_url, answers_url, ply, csv;
    std::string status_channel = "OPTRI_STATUS";
    std::vector<std::pair<std::array<int, 3>, std::string>> tracks;
    double rate = 30.0;
    long points = 2000, loops = 1, window = 8;
    double wait_s = 10.0;
    bool send = true, listen = true, quiet = false;
};

void usage(FILE *fp)
{
    std::fprintf(
        fp,
        "Usage: optri-replay --rig NAME --tracks A,B,C=FILE [--tracks A,B,C=FILE ...] [options]\n"
        "\n"
        "Replay track files to optrid as optri.keypoint_triplets_t messages and collect the\n"
        "answers.  A track file is the input of `optri triangulate` with three views per\n"
        "line: x y per view, raw pixels, in the order of the cameras A,B,C (indices into the\n"
        "rig's cameras in optrid's calibration).  point_id = file index << 32 | track index.\n"
        "\n"
        "Options (defaults in brackets):\n"
        "  --rig NAME            the rig name in optrid's calibration (required)\n"
        "  --tracks A,B,C=FILE   cameras and a track file; repeat for more files\n"
        "  --channel NAME        input channel [OPTRI_TRIPLETS_<rig>]\n"
        "  --answers NAME        answer channel [the channel with TRIPLETS replaced by POINTS,\n"
        "                        optrid's rule]\n"
        "  --lcm-url URL         LCM to publish to [LCM's default]\n"
        "  --answers-url URL     LCM to hear the answers on [the same]\n"
        "  --rate HZ             messages per second [30]; 0: as fast as the window allows\n"
        "  --points N            tracks per message [2000]\n"
        "  --loops N             passes over the files [1]; points are kept from the first\n"
        "  --window N            messages sent and not yet answered, at most [8]\n"
        "  --status-channel NAME before sending, wait (up to --wait) for optrid's status\n"
        "                        there, so that no message goes out before it listens\n"
        "                        [OPTRI_STATUS]; \"\" sends at once\n"
        "  --wait SECONDS        wait this long for the last answers [10]\n"
        "  --no-answers          publish only (e.g. into file://LOG?mode=w)\n"
        "  --answers-only        collect answers only (e.g. from file://OUT?mode=r)\n"
        "  --ply FILE            the first pass's 3-D points (status >= 0), ASCII PLY\n"
        "  --csv FILE            one row per track of the first pass: file, line, X, Y, Z,\n"
        "                        err_px2, status\n"
        "  --quiet               no progress lines\n"
        "  -h, --help            this help\n"
        "\n"
        "Exit status: 0 every message answered (or published, with --no-answers); 1 some\n"
        "were not answered in time; 2 a usage error or a file that cannot be used.\n");
}

bool parse_cameras_file(const char *arg, std::array<int, 3> *cams, std::string *file)
{
    int a, b, c, n = 0;
    if (std::sscanf(arg, "%d,%d,%d=%n", &a, &b, &c, &n) != 3 || n == 0 || arg[n] == '\0')
        return false;
    for (int v : {a, b, c})
        if (v < -128 || v > 127)
            return false;
    *cams = {a, b, c};
    *file = arg + n;
    return true;
}

enum {
    RIG = 256,
    TRACKS,
    CHANNEL,
    ANSWERS,
    LCM_URL,
    ANSWERS_URL,
    RATE,
    POINTS,
    LOOPS,
    WINDOW,
    WAIT,
    NO_ANSWERS,
    ANSWERS_ONLY,
    PLY,
    CSV,
    QUIET,
    STATUS_CHANNEL
};

/* A count given as a number ("1e3" is one); the fraction is dropped. */
bool count(const char *s, double lo, double hi, long *v)
{
    double x;
    if (!optrid::parse_number(s, lo, hi, &x))
        return false;
    *v = (long)x;
    return true;
}

/* One option (not -h) into *a; the reason when its value is refused, else
 * nullptr. */
const char *set_option(int c, const char *arg, Args *a)
{
    switch (c) {
    case RIG:
        a->rig = arg;
        return nullptr;
    case TRACKS: {
        std::array<int, 3> cams;
        std::string f;
        if (!parse_cameras_file(arg, &cams, &f))
            return "--tracks: expected A,B,C=FILE with three camera indices";
        a->tracks.emplace_back(cams, f);
        return nullptr;
    }
    case CHANNEL:
        a->channel = arg;
        return nullptr;
    case ANSWERS:
        a->answer_channel = arg;
        return nullptr;
    case LCM_URL:
        a->lcm_url = arg;
        return nullptr;
    case ANSWERS_URL:
        a->answers_url = arg;
        return nullptr;
    case RATE:
        return optrid::parse_number(arg, 0.0, 1e6, &a->rate)
                   ? nullptr
                   : "--rate: expected 0 .. 1e6 messages per second";
    case POINTS:
        return count(arg, 1, 10000000, &a->points) ? nullptr : "--points: expected 1 .. 1e7";
    case LOOPS:
        return count(arg, 1, 1e9, &a->loops) ? nullptr : "--loops: expected 1 or more";
    case WINDOW:
        return count(arg, 1, 1e6, &a->window) ? nullptr : "--window: expected 1 or more";
    case WAIT:
        return optrid::parse_number(arg, 0, 1e6, &a->wait_s) ? nullptr
                                                              : "--wait: expected seconds >= 0";
    case NO_ANSWERS:
        a->listen = false;
        return nullptr;
    case ANSWERS_ONLY:
        a->send = false;
        return nullptr;
    case PLY:
        a->ply = arg;
        return nullptr;
    case CSV:
        a->csv = arg;
        return nullptr;
    case QUIET:
        a->quiet = true;
        return nullptr;
    case STATUS_CHANNEL:
        a->status_channel = arg;
        return nullptr;
    case ':':
        return "an option needs a value";
    default:
        return "unknown option";
    }
}

/* What the options must add up to once all are read: the reason they do
 * not, else nullptr. */
const char *check_args(int argc, const Args &a)
{
    if (optind < argc)
        return "unexpected argument (track files go with --tracks A,B,C=FILE)";
    if (a.rig.empty())
        return "--rig NAME is required";
    if (a.tracks.empty())
        return "at least one --tracks A,B,C=FILE is required";
    if (!a.send && !a.listen)
        return "--no-answers and --answers-only together leave nothing to do";
    if (!a.listen && (!a.ply.empty() || !a.csv.empty()))
        return "--ply and --csv need the answers";
    return nullptr;
}

/* The command line into *a: -1 to go on, else the exit status (0 after
 * --help, 2 after a usage error, with the usage on stderr). */
int parse(int argc, char **argv, Args *a)
{
    static const struct option opts[] = {
        {"rig", required_argument, nullptr, RIG},
        {"tracks", required_argument, nullptr, TRACKS},
        {"channel", required_argument, nullptr, CHANNEL},
        {"answers", required_argument, nullptr, ANSWERS},
        {"lcm-url", required_argument, nullptr, LCM_URL},
        {"answers-url", required_argument, nullptr, ANSWERS_URL},
        {"rate", required_argument, nullptr, RATE},
        {"points", required_argument, nullptr, POINTS},
        {"loops", required_argument, nullptr, LOOPS},
        {"window", required_argument, nullptr, WINDOW},
        {"wait", required_argument, nullptr, WAIT},
        {"no-answers", no_argument, nullptr, NO_ANSWERS},
        {"answers-only", no_argument, nullptr, ANSWERS_ONLY},
        {"ply", required_argument, nullptr, PLY},
        {"csv", required_argument, nullptr, CSV},
        {"quiet", no_argument, nullptr, QUIET},
        {"status-channel", required_argument, nullptr, STATUS_CHANNEL},
        {"help", no_argument, nullptr, 'h'},
        {nullptr, 0, nullptr, 0}};
    int c;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":h", opts, nullptr)) != -1) {
        if (c == 'h') {
            usage(stdout);
            return 0;
        }
        if (const char *bad = set_option(c, optarg, a)) {
            std::fprintf(stderr, "optri-replay: %s (%s)\n\n", bad, argv[optind - 1]);
            usage(stderr);
            return 2;
        }
    }
    if (const char *bad = check_args(argc, *a)) {
        std::fprintf(stderr, "optri-replay: %s\n\n", bad);
        usage(stderr);
        return 2;
    }
    if (a->channel.empty())
        a->channel = "OPTRI_TRIPLETS_" + a->rig;
    a->answer_channel = optrid::output_channel_for(a->channel, a->answer_channel);
    return -1;
}

struct Listener {
    Answers *answers;
    int64_t bad_reported = 0;
    int64_t statuses = 0;
};

void on_status(const lcm_recv_buf_t *, const char *, void *user)
{
    static_cast<Listener *>(user)->statuses++;
}

void on_answer(const lcm_recv_buf_t *rbuf, const char *, void *user)
{
    auto *l = static_cast<Listener *>(user);
    std::string why;
    if (!l->answers->add(static_cast<const uint8_t *>(rbuf->data), rbuf->data_size,
                         optrid::now_utime(), &why) &&
        l->bad_reported++ < 5)
        std::fprintf(stderr, "optri-replay: ignored a message on the answer channel: %s\n",
                     why.c_str());
}

/* For offline logs: read as fast as possible unless the URL says otherwise. */
std::string fast_log_url(std::string url)
{
    if (url.compare(0, 7, "file://") == 0 && url.find("speed=") == std::string::npos)
        url += url.find('?') == std::string::npos ? "?speed=0" : "&speed=0";
    return url;
}

/* The --tracks files, read; false (a message on stderr) when one cannot be. */
bool read_tracks(const Args &a, std::vector<TrackFile> *files)
{
    files->resize(a.tracks.size());
    for (size_t i = 0; i < a.tracks.size(); ++i) {
        std::string error;
        TrackFile &f = (*files)[i];
        int cams[3] = {a.tracks[i].first[0], a.tracks[i].first[1], a.tracks[i].first[2]};
        if (!read_track_file(a.tracks[i].second, cams, &f, &error)) {
            std::fprintf(stderr, "optri-replay: track file %s\n", error.c_str());
            return false;
        }
        if (f.bad_lines)
            std::fprintf(stderr,
                         "optri-replay: warning: %s: %ld lines are not tracks and go as NaN "
                         "keypoints; the first is line %ld: %s\n",
                         f.path.c_str(), f.bad_lines, f.first_bad_line,
                         f.first_bad_reason.c_str());
    }
    return true;
}

/* The LCM instances: *pub to send on (with --answers-only none), *sub for
 * the answers (the same instance when the URLs are; none with
 * --no-answers).  false (a message on stderr) when one cannot be opened. */
bool open_lcm(const Args &a, Listener *listener, lcm_t **pub, lcm_t **sub)
{
    if (a.send) {
        *pub = lcm_create(a.lcm_url.empty() ? nullptr : a.lcm_url.c_str());
        if (*pub == nullptr) {
            std::fprintf(stderr, "optri-replay: cannot open LCM %s\n", a.lcm_url.c_str());
            return false;
        }
    }
    if (a.listen) {
        const std::string url = fast_log_url(a.answers_url.empty() ? a.lcm_url : a.answers_url);
        if (*pub != nullptr && (a.answers_url.empty() || a.answers_url == a.lcm_url))
            *sub = *pub;
        else
            *sub = lcm_create(url.empty() ? nullptr : url.c_str());
        if (*sub == nullptr) {
            std::fprintf(stderr, "optri-replay: cannot open LCM %s for the answers\n", url.c_str());
            return false;
        }
        lcm_subscription_t *s = lcm_subscribe(*sub, a.answer_channel.c_str(), on_answer, listener);
        lcm_subscription_set_queue_capacity(s, 0);
    }
    return true;
}

/* One run's state: the answers as they come in, the progress line, and
 * when the last answer came. */
struct Run {
    const Args &a;
    Answers &answers;
    lcm_t *sub;
    int64_t total;
    int64_t start = optrid::now_utime();
    int64_t next_progress = start + 1000000;
    int64_t sent = 0;
    bool input_ended = false;
    int64_t last_count = 0, last_change = start;
    int64_t wait_us = (int64_t)(a.wait_s * 1e6);

    /* Handle answers for up to timeout_ms, and keep the progress line and
     * the time of the last answer up to date. */
    void pump(int timeout_ms)
    {
        if (sub == nullptr || input_ended) {
            usleep((useconds_t)timeout_ms * 1000);
            return;
        }
        struct pollfd p = {lcm_get_fileno(sub), POLLIN, 0};
        if (poll(&p, 1, timeout_ms) > 0 && lcm_handle(sub) != 0)
            input_ended = true; /* the end of a log */
        const int64_t now = optrid::now_utime();
        if (answers.answered() != last_count) {
            last_count = answers.answered();
            last_change = now;
        }
        if (!a.quiet && now >= next_progress) {
            answers.progress(stderr, a.send ? sent : 0, total, now);
            next_progress = now + 1000000;
        }
    }
};

/* A daemon that has not subscribed yet would miss the first messages: wait
 * for its first status (up to --wait seconds). */
void wait_for_daemon(Run &run, const Listener &listener, lcm_subscription_t *status_sub)
{
    while (listener.statuses == 0 && !run.input_ended &&
           optrid::now_utime() - run.start <= run.wait_us)
        run.pump(50);
    if (listener.statuses == 0)
        std::fprintf(stderr,
                     "optri-replay: no optrid status on %s within %.1f s; sending "
                     "anyway\n",
                     run.a.status_channel.c_str(), run.a.wait_s);
    lcm_unsubscribe(run.sub, status_sub);
    run.last_change = optrid::now_utime();
}

/* Publish every message --loops times at --rate, with at most --window
 * unanswered; false when the answers stopped coming (said on stderr). */
bool send_all(Run &run, const std::vector<TrackFile> &files, const std::vector<MessagePlan> &plans,
              lcm_t *pub)
{
    const Args &a = run.a;
    const int64_t send_start = optrid::now_utime();
    const double period_us = a.rate > 0 ? 1e6 / a.rate : 0.0;
    for (long loop = 0; loop < a.loops; ++loop)
        for (size_t m = 0; m < plans.size(); ++m) {
            const int64_t due = send_start + (int64_t)((double)run.sent * period_us);
            for (;;) {
                const int64_t now = optrid::now_utime();
                const bool window_ok = !a.listen || run.sent - run.answers.answered() < a.window;
                if (now >= due && window_ok)
                    break;
                if (!window_ok && (run.input_ended || now - run.last_change > run.wait_us)) {
                    std::fprintf(stderr,
                                 "optri-replay: no answer for %.1f s with %lld waiting: "
                                 "is optrid serving %s?\n",
                                 a.wait_s, (long long)(run.sent - run.answers.answered()),
                                 a.channel.c_str());
                    return false;
                }
                run.pump(window_ok ? (int)std::min<int64_t>((due - now) / 1000 + 1, 100) : 50);
            }
            std::vector<uint8_t> msg =
                encode_message(files, plans[m], a.rig, run.sent, optrid::now_utime());
            if (lcm_publish(pub, a.channel.c_str(), msg.data(), (unsigned)msg.size()) != 0)
                std::fprintf(stderr, "optri-replay: LCM could not publish message %lld\n",
                             (long long)run.sent);
            run.sent++;
            if (!a.quiet && !a.listen && optrid::now_utime() >= run.next_progress) {
                std::fprintf(stderr, "optri-replay: sent %lld/%lld\n", (long long)run.sent,
                             (long long)run.total);
                run.next_progress = optrid::now_utime() + 1000000;
            }
        }
    return true;
}

/* The summary on stdout, --ply and --csv; the exit status (0, 1 when
 * answers are missing, 2 when a file could not be written). */
int report(const Run &run, const std::vector<TrackFile> &files,
           const std::vector<MessagePlan> &plans, int64_t expected, double seconds)
{
    const Args &a = run.a;
    std::printf("optri-replay: rig %s, %zu track file%s, %zu message%s x %ld loop%s on %s\n",
                a.rig.c_str(), files.size(), files.size() == 1 ? "" : "s", plans.size(),
                plans.size() == 1 ? "" : "s", a.loops, a.loops == 1 ? "" : "s", a.channel.c_str());
    if (a.listen)
        run.answers.summary(stdout, expected, seconds, a.send);
    else
        std::printf("messages: %lld published in %.2f s\n", (long long)run.sent, seconds);
    int status = 0;
    std::string error;
    if (!a.ply.empty() && !run.answers.write_ply(a.ply, &error)) {
        std::fprintf(stderr, "optri-replay: --ply %s\n", error.c_str());
        status = 2;
    }
    if (!a.csv.empty() && !run.answers.write_csv(a.csv, &error)) {
        std::fprintf(stderr, "optri-replay: --csv %s\n", error.c_str());
        status = 2;
    }
    if (a.listen && run.answers.answered() < expected) {
        std::fprintf(stderr, "optri-replay: %lld of %lld messages were not answered\n",
                     (long long)(expected - run.answers.answered()), (long long)expected);
        status = status ? status : 1;
    }
    return status;
}

} // namespace

int main(int argc, char **argv)
{
    Args a;
    int rc = parse(argc, argv, &a);
    if (rc >= 0)
        return rc;
    std::vector<TrackFile> files;
    if (!read_tracks(a, &files))
        return 2;
    const std::vector<MessagePlan> plans = plan_messages(files, (size_t)a.points);

    lcm_t *pub = nullptr, *sub = nullptr;
    Answers answers(files, plans);
    Listener listener{&answers};
    if (!open_lcm(a, &listener, &pub, &sub))
        return 2;
    lcm_subscription_t *status_sub = nullptr;
    if (a.send && a.listen && !a.status_channel.empty())
        status_sub = lcm_subscribe(sub, a.status_channel.c_str(), on_status, &listener);

    Run run{a, answers, sub, (int64_t)plans.size() * a.loops};
    if (status_sub != nullptr)
        wait_for_daemon(run, listener, status_sub);
    if (a.send)
        send_all(run, files, plans, pub);
    const int64_t expected = a.send ? run.sent : run.total;
    if (a.listen) {
        /* The last answers: until all are in, the log ends, or --wait
         * seconds pass without one. */
        run.last_change = optrid::now_utime();
        while (answers.answered() < expected && !run.input_ended &&
               optrid::now_utime() - run.last_change <= run.wait_us)
            run.pump(50);
    }
    const double seconds = (double)(optrid::now_utime() - run.start) * 1e-6;
    const int status = report(run, files, plans, expected, seconds);
    if (sub != nullptr && sub != pub)
        lcm_destroy(sub);
    if (pub != nullptr)
        lcm_destroy(pub);
    return status;
}
