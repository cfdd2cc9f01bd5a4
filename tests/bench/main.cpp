/*
 * optri_bench -- per-point times of optri against OpenCV 4.6 (issue 5).
 *
 * Built with the tests, never run by CTest (speed is measured here, not
 * asserted in a test); `make bench` runs it.  See README-section.md and
 * `optri_bench --help`.
 */
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>

#include <optri/optri.h>

#include "bench.hpp"
#include "machine.hpp"

#ifndef OPTRI_HOUSE_DIR
#define OPTRI_HOUSE_DIR ""
#endif
#ifndef OPTRI_BENCH_BUILD_TYPE
#define OPTRI_BENCH_BUILD_TYPE ""
#endif

using optri_bench::Options;

namespace
{

void usage(const Options &d)
{
    std::printf(
        "usage: optri_bench [--points N] [--reps R] [--slow-points M] [--nview-points M]\n"
        "                   [--house DIR | --no-house] [--only PART] [--quick] [--strict] "
        "[--help]\n"
        "\n"
        "Times optri (batch API and OpenCV drop-in) against cv::triangulatePoints and\n"
        "cv::correctMatches on the same sigma = %g px noisy points, one thread unless stated,\n"
        "and prints Markdown tables (median, min, max per-point microseconds over R\n"
        "interleaved repetitions after one warm-up), the target ratios of issue 5 with\n"
        "PASS/FAIL, the accuracy reached, then 2 .. 16 views (full and partial tracks,\n"
        "forward motion) against optri's linear method, and the Oxford Model House tracks.\n"
        "\n"
        "  --points N        synthetic points per run, 1 .. 10^7 (default %zu)\n"
        "  --reps R          timed repetitions, 1 .. 1000 (default %d)\n"
        "  --slow-points M   points for the slow solvers, OPTRI_SOLVER_PAPER and _NORMAL\n"
        "                    (default %zu; a subset of the same points)\n"
        "  --nview-points M  points of each N-view row (default %zu; forward motion: at most\n"
        "                    1000)\n"
        "  --only PART       run one part: synthetic (2 and 3 views), nview, robust or house\n"
        "  --house DIR       Model House directory (default: $OPTRI_HOUSE_DIR, else the\n"
        "                    build's %s)\n"
        "  --no-house        skip the Model House part\n"
        "  --quick           smoke run: 5000 points, 3 reps, 1000 slow-solver points,\n"
        "                    2000 N-view points\n"
        "  --strict          exit with status 1 when a target fails (default: 0)\n"
        "  --help            this text\n",
        d.sigma, d.points, d.reps, d.slow_points, d.nview_points, OPTRI_HOUSE_DIR);
}

/* A decimal count in [1, hi]; the caps keep the result buffers
 * (sizeof(optri_result_t) a point) and the run time finite. */
bool parse_count(const char *s, long hi, long &out)
{
    char *end = nullptr;
    errno = 0;
    const long v = std::strtol(s, &end, 10);
    if (end == s || *end != '\0' || errno != 0 || v < 1 || v > hi) {
        return false;
    }
    out = v;
    return true;
}

/* 0: run, 1: bad arguments, 2: --help printed. */
int parse(int argc, char **argv, Options &o)
{
    const Options d;
    const char *env = std::getenv("OPTRI_HOUSE_DIR");
    o.house_dir = env && *env ? env : OPTRI_HOUSE_DIR;
    bool points_set = false, slow_set = false, reps_set = false, nview_set = false;
    for (int i = 1; i < argc; i++) {
        const std::string a = argv[i];
        const bool has_value = i + 1 < argc;
        long v = 0;
        if (a == "--help" || a == "-h") {
            usage(d);
            return 2;
        } else if (a == "--quick") {
            if (!points_set) {
                o.points = 5000;
            }
            if (!slow_set) {
                o.slow_points = 1000;
            }
            if (!reps_set) {
                o.reps = 3;
            }
            o.house_points = 3000;
            if (!nview_set) {
                o.nview_points = 2000;
            }
        } else if (a == "--strict") {
            o.strict = true;
        } else if (a == "--no-house") {
            o.house_dir.clear();
        } else if (a == "--house" && has_value) {
            o.house_dir = argv[++i];
        } else if (a == "--points" && has_value && parse_count(argv[i + 1], 10000000, v)) {
            o.points = static_cast<size_t>(v);
            points_set = true;
            i++;
        } else if (a == "--slow-points" && has_value && parse_count(argv[i + 1], 10000000, v)) {
            o.slow_points = static_cast<size_t>(v);
            slow_set = true;
            i++;
        } else if (a == "--nview-points" && has_value && parse_count(argv[i + 1], 10000000, v)) {
            o.nview_points = static_cast<size_t>(v);
            nview_set = true;
            i++;
        } else if (a == "--only" && has_value &&
                   (std::strcmp(argv[i + 1], "synthetic") == 0 ||
                    std::strcmp(argv[i + 1], "nview") == 0 ||
                    std::strcmp(argv[i + 1], "robust") == 0 ||
                    std::strcmp(argv[i + 1], "house") == 0)) {
            o.only = argv[++i];
        } else if (a == "--reps" && has_value && parse_count(argv[i + 1], 1000, v)) {
            o.reps = static_cast<int>(v);
            reps_set = true;
            i++;
        } else {
            const bool takes_value = a == "--points" || a == "--reps" || a == "--slow-points" ||
                                     a == "--nview-points" || a == "--only" || a == "--house";
            std::fprintf(stderr, "optri_bench: %s '%s' (see --help)\n",
                         takes_value ? "missing or bad value for" : "unknown argument", a.c_str());
            return 1;
        }
    }
    return 0;
}

void header(const Options &o)
{
    const optri_bench::Machine m = optri_bench::read_machine();
    std::printf("# optri_bench\n\n");
    std::printf("machine:   %s, %d online cores, load average %s (1, 5, 15 min) at start\n",
                m.cpu_model.c_str(), m.cores, optri_bench::load_average().c_str());
    std::printf("software:  optri %d.%d.%d (OPTRI_MAX_VIEWS %d), OpenCV %s (cv::setNumThreads(1)), "
                "%s, build type %s\n",
                OPTRI_VERSION_MAJOR, OPTRI_VERSION_MINOR, OPTRI_VERSION_PATCH, OPTRI_MAX_VIEWS,
                CV_VERSION, "gcc " __VERSION__,
                *OPTRI_BENCH_BUILD_TYPE ? OPTRI_BENCH_BUILD_TYPE : "(none)");
    std::printf("input:     %zu points (PAPER and NORMAL solvers: the first %zu; N views: %zu), "
                "sigma = %g px, %d repetitions after 1 warm-up, contenders interleaved\n",
                o.points, std::min(o.points, o.slow_points), o.nview_points, o.sigma, o.reps);
    const std::string bt = OPTRI_BENCH_BUILD_TYPE;
    if (bt.empty() || bt == "Debug") {
        std::printf("WARNING:   the libraries were built without optimisation (build type '%s');"
                    " these times mean little\n",
                    bt.c_str());
    }
#ifdef OPTRI_BENCH_SANITIZED
    std::printf("WARNING:   built with ASan+UBSan (OPTRI_SANITIZE=ON); these times mean little\n");
#endif
    const double load = optri_bench::load_1min();
    if (m.cores > 0 && load > 0.5 * m.cores) {
        std::printf("WARNING:   the machine is busy (load %.2f on %d cores): times are noisy and "
                    "the 2-thread speed-up is understated\n",
                    load, m.cores);
    }
    std::printf("\n");
}

} // namespace

int main(int argc, char **argv)
{
    Options o;
    const int p = parse(argc, argv, o);
    if (p != 0) {
        return p == 2 ? 0 : 1;
    }
    // "One thread unless stated": OpenCV's own parallel_for_ pool off, so
    // that no contender gets a second core the others do not.
    cv::setNumThreads(1);
    header(o);
    const auto t0 = std::chrono::steady_clock::now();
    int failed = 0;
    try {
        if (o.only.empty() || o.only == "synthetic") {
            failed += optri_bench::run_synthetic(o);
        }
        if (o.only.empty() || o.only == "nview") {
            failed += optri_bench::run_nview(o);
        }
        if (o.only.empty() || o.only == "robust") {
            failed += optri_bench::run_robust(o);
        }
        if ((o.only.empty() || o.only == "house") && !o.house_dir.empty()) {
            optri_bench::run_house(o);
        }
    } catch (const std::exception &e) {
        std::fprintf(stderr, "optri_bench: %s\n", e.what());
        return 1;
    }
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("\nload average %s at the end; %.1f s in all; %d target(s) failed\n",
                optri_bench::load_average().c_str(), s, failed);
    return o.strict && failed > 0 ? 1 : 0;
}
