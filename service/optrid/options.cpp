/*
 * options.cpp -- getopt_long() over optrid's options; --help prints every
 * default.
 */
#include "options.hpp"

#include <cstring>
#include <limits>

#include <getopt.h>
#include <unistd.h>

#include "numbers.hpp"
#include "optri/optri.h"

namespace optrid
{

namespace
{

enum {
    OPT_CONFIG = 256,
    OPT_LCM_URL,
    OPT_OUTPUT_URL,
    OPT_INPUT,
    OPT_OUTPUT,
    OPT_CALIBRATION_CHANNEL,
    OPT_STATUS_CHANNEL,
    OPT_THREADS,
    OPT_MAX_POINTS,
    OPT_MAX_ERROR,
    OPT_QUEUE,
    OPT_STATUS_PERIOD,
    OPT_METHOD,
    OPT_CHECK,
    OPT_QUIET,
    OPT_VERSION
};

/* Far above any real use, and keep a typo from asking for gigabytes. */
constexpr long kMaxThreads = 1024;
constexpr long kMaxMaxPoints = 10000000;
constexpr long kMaxQueue = 100000;

int online_cpus()
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n < 1 ? 1 : (n > kMaxThreads ? (int)kMaxThreads : (int)n);
}

void usage_error(FILE *err, const std::string &what)
{
    std::fprintf(err, "optrid: %s\n\n", what.c_str());
    print_usage(err);
}

} // namespace

void print_usage(FILE *fp)
{
    const LoopConfig d;
    std::fprintf(
        fp,
        "Usage: optrid --config FILE [options]\n"
        "       optrid --config FILE --check\n"
        "\n"
        "The optri LCM daemon: answers every optri.keypoint_triplets_t on the input\n"
        "channels with one optri.points3d_t of optimal 3-D points.\n"
        "\n"
        "Options (defaults in brackets):\n"
        "  --config FILE               the rigs: an OpenCV FileStorage file, YAML or JSON\n"
        "                              (required; see the README for the format)\n"
        "  --check                     read and check FILE, print the rigs, exit\n"
        "  --lcm-url URL               LCM to receive from [LCM's default: $LCM_DEFAULT_URL,\n"
        "                              else udpm://239.255.76.67:7667?ttl=0].  A udpm://\n"
        "                              URL without recv_buf_size gets one for the queue\n"
        "                              (128 KiB a queued message, at least 8 MiB).  A\n"
        "                              file://LOG[?mode=r] input is processed offline: as\n"
        "                              fast as the workers go (speed=0 unless given), and\n"
        "                              the daemon exits at the end of the log\n"
        "  --output-url URL            LCM to publish answers and statuses to [the same]\n"
        "                              e.g. file://OUT.log?mode=w (never an input file)\n"
        "  --input REGEX               input channels, LCM regex (whole name) [%s]\n"
        "  --output NAME               answer channel [the input channel with TRIPLETS or\n"
        "                              TRACKS replaced by POINTS, or with _POINTS appended]\n"
        "  --calibration-channel NAME  rig_calibration_t updates [%s]\n"
        "  --status-channel NAME       daemon_status_t, about once a second [%s]\n"
        "  --status-period SECONDS     time between statuses [%g]\n"
        "  --threads N                 worker threads [%d: one per online CPU]\n"
        "  --queue N                   messages waiting for a worker before new ones are\n"
        "                              answered MESSAGE_OVERLOADED [%zu]\n"
        "  --max-points N              larger messages are answered MESSAGE_TOO_MANY_POINTS\n"
        "                              [%lld]\n"
        "  --max-error PX2             ok points with err_px2 above this get\n"
        "                              STATUS_REJECTED, still sent [off]\n"
        "  --method optimal|linear     optimal correction, or the linear DLT [optimal]\n"
        "  --quiet                     no progress lines on stderr\n"
        "  -h, --help                  print this help and exit\n"
        "      --version               print the version and exit\n"
        "\n"
        "SIGINT, SIGTERM: stop receiving once what LCM's queue and the socket hold is\n"
        "received, finish it, publish a last status (exiting = 1), exit 0.  A second\n"
        "signal answers what is still queued or arriving MESSAGE_OVERLOADED.\n"
        "\n"
        "Exit status: 0 a clean stop or the end of a whole offline log; 1 LCM failed;\n"
        "2 a usage error or a calibration file that cannot be used; 3 the offline log\n"
        "is damaged (each place named by byte offset; what could be read is answered).\n",
        d.input_regex.c_str(), d.calibration_channel.c_str(), d.status_channel.c_str(),
        d.status_period_s, online_cpus(), d.queue_capacity, (long long)HandlerConfig().max_points);
}

namespace
{

/* An option that names something (a file, a URL, a channel); false when c
 * is not one. */
bool set_name(int c, const char *arg, Options *opt)
{
    switch (c) {
    case OPT_CONFIG:
        opt->config_path = arg;
        return true;
    case OPT_LCM_URL:
        opt->lcm_url = arg;
        return true;
    case OPT_OUTPUT_URL:
        opt->output_url = arg;
        return true;
    case OPT_INPUT:
        opt->loop.input_regex = arg;
        return true;
    case OPT_OUTPUT:
        opt->loop.output_channel = arg;
        return true;
    case OPT_CALIBRATION_CHANNEL:
        opt->loop.calibration_channel = arg;
        return true;
    case OPT_STATUS_CHANNEL:
        opt->loop.status_channel = arg;
        return true;
    default:
        return false;
    }
}

/* A count or a quantity (c is one of them), range-checked; false with *why. */
bool set_number(int c, const char *arg, Options *opt, std::string *why)
{
    const std::string quoted = std::string("'") + arg + "'";
    long long v;
    switch (c) {
    case OPT_THREADS:
        if (!parse_integer(arg, 1, kMaxThreads, &v)) {
            *why = "--threads: " + quoted + " is not 1 .. " + std::to_string(kMaxThreads);
            return false;
        }
        opt->loop.threads = (int)v;
        return true;
    case OPT_MAX_POINTS:
        if (!parse_integer(arg, 0, kMaxMaxPoints, &v)) {
            *why = "--max-points: " + quoted + " is not 0 .. " + std::to_string(kMaxMaxPoints);
            return false;
        }
        opt->handler.max_points = v;
        return true;
    case OPT_MAX_ERROR:
        if (!parse_number(arg, 0.0, std::numeric_limits<double>::max(),
                          &opt->handler.max_error_px2)) {
            *why = "--max-error: " + quoted + " is not a number >= 0 (pixels^2)";
            return false;
        }
        return true;
    case OPT_QUEUE:
        if (!parse_integer(arg, 1, kMaxQueue, &v)) {
            *why = "--queue: " + quoted + " is not 1 .. " + std::to_string(kMaxQueue);
            return false;
        }
        opt->loop.queue_capacity = (size_t)v;
        return true;
    case OPT_STATUS_PERIOD:
        if (!parse_number(arg, 0.001, 3600.0, &opt->loop.status_period_s)) {
            *why = "--status-period: " + quoted + " is not 0.001 .. 3600 seconds";
            return false;
        }
        return true;
    default:
        *why = "option " + std::to_string(c) + " is not a number option";
        return false;
    }
}

bool set_method(const char *arg, Options *opt, std::string *why)
{
    if (std::strcmp(arg, "optimal") == 0) {
        opt->handler.options.method = OPTRI_METHOD_OPTIMAL;
    } else if (std::strcmp(arg, "linear") == 0) {
        opt->handler.options.method = OPTRI_METHOD_LINEAR;
    } else {
        *why = std::string("--method: '") + arg + "' is not optimal or linear";
        return false;
    }
    return true;
}

/* What the options must add up to once all are read; false with *why. */
bool check_complete(int argc, char **argv, const Options &opt, std::string *why)
{
    if (optind < argc) {
        *why = std::string("unexpected argument '") + argv[optind] + "'";
        return false;
    }
    if (opt.config_path.empty()) {
        *why = "--config FILE is required";
        return false;
    }
    for (const std::string *ch : {&opt.loop.calibration_channel, &opt.loop.status_channel})
        if (ch->empty()) {
            *why = "channel names may not be empty";
            return false;
        }
    return true;
}

} // namespace

ParseOutcome parse_options(int argc, char **argv, Options *opt, FILE *out, FILE *err)
{
    static const struct option long_options[] = {
        {"config", required_argument, nullptr, OPT_CONFIG},
        {"lcm-url", required_argument, nullptr, OPT_LCM_URL},
        {"output-url", required_argument, nullptr, OPT_OUTPUT_URL},
        {"input", required_argument, nullptr, OPT_INPUT},
        {"output", required_argument, nullptr, OPT_OUTPUT},
        {"calibration-channel", required_argument, nullptr, OPT_CALIBRATION_CHANNEL},
        {"status-channel", required_argument, nullptr, OPT_STATUS_CHANNEL},
        {"threads", required_argument, nullptr, OPT_THREADS},
        {"max-points", required_argument, nullptr, OPT_MAX_POINTS},
        {"max-error", required_argument, nullptr, OPT_MAX_ERROR},
        {"queue", required_argument, nullptr, OPT_QUEUE},
        {"status-period", required_argument, nullptr, OPT_STATUS_PERIOD},
        {"method", required_argument, nullptr, OPT_METHOD},
        {"check", no_argument, nullptr, OPT_CHECK},
        {"quiet", no_argument, nullptr, OPT_QUIET},
        {"help", no_argument, nullptr, 'h'},
        {"version", no_argument, nullptr, OPT_VERSION},
        {nullptr, 0, nullptr, 0}};

    *opt = Options();
    opt->loop.threads = online_cpus();
    int c;
    std::string why;
    opterr = 0;
    while ((c = getopt_long(argc, argv, ":h", long_options, nullptr)) != -1) {
        if (set_name(c, optarg, opt))
            continue;
        switch (c) {
        case OPT_THREADS:
        case OPT_MAX_POINTS:
        case OPT_MAX_ERROR:
        case OPT_QUEUE:
        case OPT_STATUS_PERIOD:
            if (!set_number(c, optarg, opt, &why)) {
                usage_error(err, why);
                return ParseOutcome::usage_error;
            }
            break;
        case OPT_METHOD:
            if (!set_method(optarg, opt, &why)) {
                usage_error(err, why);
                return ParseOutcome::usage_error;
            }
            break;
        case OPT_CHECK:
            opt->check_only = true;
            break;
        case OPT_QUIET:
            opt->loop.verbose = false;
            break;
        case 'h':
            print_usage(out);
            return ParseOutcome::done;
        case OPT_VERSION:
            std::fprintf(out, "optrid %d.%d.%d\n", OPTRI_VERSION_MAJOR, OPTRI_VERSION_MINOR,
                         OPTRI_VERSION_PATCH);
            return ParseOutcome::done;
        case ':':
            usage_error(err, std::string(argv[optind - 1]) + " needs a value");
            return ParseOutcome::usage_error;
        default:
            usage_error(err, std::string("unknown option '") + argv[optind - 1] + "'");
            return ParseOutcome::usage_error;
        }
    }
    if (!check_complete(argc, argv, *opt, &why)) {
        usage_error(err, why);
        return ParseOutcome::usage_error;
    }
    return ParseOutcome::run;
}

} // namespace optrid
