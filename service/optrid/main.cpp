/*
 * main.cpp -- optrid: options, start-up checks, signals, then the loop.
 *
 * Everything that can be checked before the first message is checked
 * first (the options, the calibration file, the channel regex, the LCM
 * URLs), so a daemon that cannot serve stops at once with exit status 2 and
 * publishes nothing.
 *
 * Signals.  SIGINT and SIGTERM are handled explicitly (a daemon started
 * from `cmd &` inherits SIGINT ignored, and a parent may have blocked
 * them): the handler writes one byte to a self-pipe that the loop polls
 * beside LCM's descriptor.
 */
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <lcm/lcm.h>

#include "calibration.hpp"
#include "loop.hpp"
#include "numbers.hpp"
#include "options.hpp"
#include "receive_socket.hpp"

namespace
{

int g_stop_pipe[2] = {-1, -1};

extern "C" void on_stop_signal(int)
{
    const int saved = errno;
    const char c = 's';
    ssize_t n = write(g_stop_pipe[1], &c, 1);
    (void)n;
    errno = saved;
}

bool install_signals()
{
    if (pipe(g_stop_pipe) != 0)
        return false;
    for (int fd : g_stop_pipe) {
        fcntl(fd, F_SETFD, FD_CLOEXEC);
        fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK);
    }
    struct sigaction sa;
    std::memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_stop_signal;
    sigemptyset(&sa.sa_mask);
    if (sigaction(SIGINT, &sa, nullptr) != 0 || sigaction(SIGTERM, &sa, nullptr) != 0)
        return false;
    /* A subscriber that goes away must not kill the daemon through a pipe
     * (LCM's tcpq provider, or stderr into a closed pipe). */
    std::memset(&sa, 0, sizeof sa);
    sa.sa_handler = SIG_IGN;
    sigaction(SIGPIPE, &sa, nullptr);
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    return sigprocmask(SIG_UNBLOCK, &set, nullptr) == 0;
}

bool starts_with(const std::string &s, const char *prefix)
{
    return s.compare(0, std::strlen(prefix), prefix) == 0;
}

std::string file_of_url(const std::string &url)
{
    std::string path = url.substr(std::strlen("file://"));
    size_t q = path.find('?');
    return q == std::string::npos ? path : path.substr(0, q);
}

/* The same file: one device and inode, whatever the path's spelling. */
bool same_file(const struct stat &a, const std::string &path)
{
    struct stat b;
    return stat(path.c_str(), &b) == 0 && a.st_dev == b.st_dev && a.st_ino == b.st_ino;
}

/*
 * An output URL: a file:// log is written with mode=w or mode=a, and is
 * never one of optrid's inputs (the calibration file, or the input log
 * when `input` is given), which mode=w would truncate before the first
 * event is read.
 */
bool check_output_url(const std::string &url, const std::string &config_path,
                      const struct stat *input)
{
    if (!starts_with(url, "file://"))
        return true;
    std::string mode;
    if (!optrid::url_param(url, "mode", &mode) || (mode != "w" && mode != "a")) {
        std::fprintf(stderr,
                     "optrid: --output-url %s: an output log is written with mode=w or mode=a\n",
                     url.c_str());
        return false;
    }
    const std::string path = file_of_url(url);
    struct stat cfg;
    const bool have_cfg = stat(config_path.c_str(), &cfg) == 0;
    if ((input && same_file(*input, path)) || (have_cfg && same_file(cfg, path))) {
        std::fprintf(stderr,
                     "optrid: --output-url %s is the same file as the %s: writing the answers "
                     "there would destroy it\n",
                     url.c_str(), input && same_file(*input, path) ? "input log" : "--config file");
        return false;
    }
    return true;
}

/* A file:// input: offline, from optrid's own log reader. */
bool offline_input(const std::string &in_url, const std::string &output_url,
                   const std::string &config_path, optrid::LoopConfig *loop)
{
    const std::string path = file_of_url(in_url);
    const size_t q = in_url.find('?');
    for (size_t at = q; at != std::string::npos;) {
        const size_t end = in_url.find('&', at + 1);
        const std::string kv = in_url.substr(at + 1, end == std::string::npos ? end : end - at - 1);
        const std::string key = kv.substr(0, kv.find('='));
        const std::string value = kv.find('=') == std::string::npos ? "" : kv.substr(kv.find('=') + 1);
        if (key == "mode" && value != "r") {
            std::fprintf(stderr, "optrid: --lcm-url %s: an input log is read with mode=r\n",
                         in_url.c_str());
            return false;
        } else if (key == "speed") {
            if (!optrid::parse_number(value.c_str(), 0.0, 1e9, &loop->offline_speed)) {
                std::fprintf(stderr,
                             "optrid: --lcm-url %s: speed=%s is not a number >= 0 (0: as fast "
                             "as the workers go)\n",
                             in_url.c_str(), value.c_str());
                return false;
            }
        } else if (key == "start_timestamp") {
            long long ts;
            if (!optrid::parse_integer(value.c_str(), std::numeric_limits<long long>::min(),
                                       std::numeric_limits<long long>::max(), &ts)) {
                std::fprintf(stderr,
                             "optrid: --lcm-url %s: start_timestamp=%s is not an integer "
                             "(microseconds)\n",
                             in_url.c_str(), value.c_str());
                return false;
            }
            loop->offline_start_timestamp = ts;
        } else if (key != "mode") {
            std::fprintf(stderr,
                         "optrid: --lcm-url %s: unknown parameter '%s' (an input log takes "
                         "mode=r, speed and start_timestamp)\n",
                         in_url.c_str(), key.c_str());
            return false;
        }
        at = end;
    }
    if (output_url.empty() || output_url == in_url) {
        std::fprintf(stderr,
                     "optrid: --lcm-url %s is a log read offline: give --output-url for the "
                     "answers (e.g. file://points.log?mode=w)\n",
                     in_url.c_str());
        return false;
    }
    struct stat sb;
    if (stat(path.c_str(), &sb) != 0) {
        std::fprintf(stderr, "optrid: input log %s: %s\n", path.c_str(), std::strerror(errno));
        return false;
    }
    if (!S_ISREG(sb.st_mode)) {
        std::fprintf(stderr, "optrid: input log %s: not a regular file\n", path.c_str());
        return false;
    }
    if (!check_output_url(output_url, config_path, &sb))
        return false;
    loop->offline = true;
    loop->offline_log = path;
    return true;
}

void print_rigs(FILE *fp, const std::string &path, const optrid::Calibration &cal)
{
    std::fprintf(fp, "%s: %zu rig%s\n", path.c_str(), cal.size(), cal.size() == 1 ? "" : "s");
    for (const auto &kv : cal) {
        const optrid::Rig &rig = *kv.second;
        std::fprintf(fp, "  rig \"%s\", version %lld, %zu cameras:\n", rig.name.c_str(),
                     (long long)rig.version, rig.cameras.size());
        for (size_t i = 0; i < rig.cameras.size(); ++i) {
            const optrid::Camera &c = rig.cameras[i];
            std::fprintf(fp, "    %zu \"%s\" %dx%d, %s, %s\n", i, c.name.c_str(), c.width, c.height,
                         c.has_K ? "K R t" : "P",
                         c.D.empty()
                             ? "no distortion"
                             : (std::to_string(c.D.size()) + " distortion coefficients").c_str());
        }
    }
}

} // namespace

int main(int argc, char **argv)
{
    optrid::Options opt;
    switch (optrid::parse_options(argc, argv, &opt, stdout, stderr)) {
    case optrid::ParseOutcome::run:
        break;
    case optrid::ParseOutcome::done:
        return std::fflush(stdout) == 0 ? 0 : 1;
    default:
        return 2;
    }

    optrid::Calibration cal;
    std::string error;
    if (!optrid::load_calibration_file(opt.config_path, &cal, &error)) {
        std::fprintf(stderr, "optrid: calibration file %s\n", error.c_str());
        return 2;
    }
    if (opt.check_only) {
        print_rigs(stdout, opt.config_path, cal);
        return std::fflush(stdout) == 0 ? 0 : 1;
    }

    /* The regex, and channels that would loop back: answers on the input,
     * or on the calibration or status channel that every daemon reads. */
    error.clear();
    if (!optrid::channel_matches(opt.loop.input_regex, "", &error) && !error.empty()) {
        std::fprintf(stderr, "optrid: --input '%s' is not a valid regex: %s\n",
                     opt.loop.input_regex.c_str(), error.c_str());
        return 2;
    }
    if (!opt.loop.output_channel.empty() &&
        optrid::channel_matches(opt.loop.input_regex, opt.loop.output_channel, nullptr)) {
        std::fprintf(stderr,
                     "optrid: --output %s matches --input '%s': the daemon would receive its own "
                     "answers\n",
                     opt.loop.output_channel.c_str(), opt.loop.input_regex.c_str());
        return 2;
    }
    for (const std::string *ch : {&opt.loop.calibration_channel, &opt.loop.status_channel})
        if (opt.loop.output_channel == *ch) {
            std::fprintf(stderr,
                         "optrid: --output %s is the %s channel, which every daemon reads: "
                         "answers there would be taken for %s\n",
                         ch->c_str(), ch == &opt.loop.status_channel ? "status" : "calibration",
                         ch == &opt.loop.status_channel ? "statuses" : "calibrations");
            return 2;
        }
    if (opt.loop.calibration_channel == opt.loop.status_channel) {
        std::fprintf(stderr,
                     "optrid: --calibration-channel and --status-channel are both %s: statuses "
                     "would be read as calibrations\n",
                     opt.loop.status_channel.c_str());
        return 2;
    }

    /* The URLs, checked before anything is opened. */
    std::string in_url = opt.lcm_url;
    if (in_url.empty())
        in_url = std::getenv("LCM_DEFAULT_URL") ? std::getenv("LCM_DEFAULT_URL")
                                                : optrid::kLcmDefaultUrl;
    if (starts_with(in_url, "file://")) {
        if (!offline_input(in_url, opt.output_url, opt.config_path, &opt.loop))
            return 2;
    } else if (!check_output_url(opt.output_url, opt.config_path, nullptr)) {
        return 2;
    }
    /* A udpm:// input gets a receive buffer for its queue unless its URL
     * sets one (LCM leaves it to the kernel's default). */
    bool added = false;
    std::string given;
    if (optrid::udpm_port(in_url, &opt.loop.receive_port)) {
        in_url = optrid::with_receive_buffer(
            in_url, optrid::receive_buffer_for_queue(opt.loop.queue_capacity), &added);
        optrid::url_param(in_url, "recv_buf_size", &given);
        opt.loop.receive_buffer_asked = std::atoi(given.c_str());
    }

    if (!install_signals()) {
        std::fprintf(stderr, "optrid: cannot install the signal handlers: %s\n",
                     std::strerror(errno));
        return 1;
    }

    lcm_t *in = nullptr;
    if (!opt.loop.offline) {
        in = lcm_create(in_url.c_str());
        if (in == nullptr) {
            std::fprintf(stderr, "optrid: cannot open LCM %s\n", in_url.c_str());
            return 1;
        }
    }
    lcm_t *out = in;
    if (opt.loop.offline || (!opt.output_url.empty() && opt.output_url != opt.lcm_url)) {
        out = lcm_create(opt.output_url.c_str());
        if (out == nullptr) {
            std::fprintf(stderr, "optrid: cannot open LCM %s for the output\n",
                         opt.output_url.c_str());
            if (in)
                lcm_destroy(in);
            return 1;
        }
    }

    char host[256] = "localhost";
    gethostname(host, sizeof host - 1);
    opt.loop.daemon_id = std::string(host) + ":" + std::to_string((long)getpid());
    opt.handler.daemon_id = opt.loop.daemon_id;
    opt.loop.set_priorities = true;
    if (opt.loop.verbose)
        std::fprintf(stderr, "optrid: %s: %zu rig%s; input '%s' on %s%s; %d thread%s, queue %zu\n",
                     opt.loop.daemon_id.c_str(), cal.size(), cal.size() == 1 ? "" : "s",
                     opt.loop.input_regex.c_str(),
                     opt.loop.offline ? opt.loop.offline_log.c_str() : in_url.c_str(),
                     opt.loop.offline ? " (offline)" : added ? " (recv_buf_size added)" : "",
                     opt.loop.threads, opt.loop.threads == 1 ? "" : "s", opt.loop.queue_capacity);

    const int rc = optrid::run_loop(opt.loop, opt.handler,
                              std::make_shared<const optrid::Calibration>(std::move(cal)), in, out,
                              g_stop_pipe[0]);
    if (out != in)
        lcm_destroy(out);
    if (in)
        lcm_destroy(in);
    return rc;
}
