/*
 * optrid_bench -- optrid's sustained throughput and latency, against the
 * library's raw batch call on the same points and thread count (issue 8).
 *
 * Built with the tests, never run by CTest; `make bench` runs it through
 * optrid_bench.sh (inside a private network namespace as root: a real
 * optrid process, real udpm:// sockets; otherwise in-process over memq://).
 *
 * Two measurements, on messages of --points points (three cameras without
 * distortion, sigma 1 px, a pool of 16 point sets):
 *
 *   at --rate messages/s for --seconds: the points per second answered, the
 *   latency p50/p99 from publish to the answer's arrival (what a subscriber
 *   sees) and optrid's own latency_us (socket receipt to publish), against
 *   the batch time of one message;
 *
 *   capacity, --rounds times: --capacity-messages messages as fast as optrid
 *   answers them (a window of 2 x threads + 2 in flight), interleaved with
 *   the same messages through optri_rig_triangulate_batch() with
 *   n_threads = --threads in this process.  The ratio of the two speeds
 *   (mean wall time per message of each in the round; optrid's from its
 *   first answer to its last) is the share of the raw batch speed that
 *   survives LCM and the service; medians over the short rounds, so that a
 *   burst of other work on a shared machine spoils a round, not the result.
 *   The same ratio in CPU time (optrid's process; this process for the
 *   batch call) is printed too: waiting for a core does not move it.
 *
 * With --distorted, also: optrid's undistortion of one message's keypoints
 * (Newton on OpenCV's lens model, one thread) against cv::undistortPoints
 * run to the same forward error (TermCriteria(COUNT | EPS, 1000, 1e-8)),
 * the way a user would get converged points from OpenCV; medians of 15
 * interleaved rounds, over the pool's keypoints and over a grid of the whole
 * image (its corners are where the fixed point needs the most iterations).
 *
 * Targets (issue 8): capacity ratio >= 0.8; p50 latency <= 1.5 x the batch
 * time of one message.  Both machines and runs are noisy: the numbers are
 * medians, and the load average is printed.
 */
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <getopt.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <lcm/lcm.h>
#include <opencv2/calib3d.hpp>

#include "calibration.hpp"
#include "handler.hpp"
#include "loop.hpp"
#include "machine.hpp"
#include "optri/optri.h"
#include "optri_keypoint_triplets_t.h"
#include "undistort.hpp"
#include "wire.hpp"

namespace
{

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t)
{
    return std::chrono::duration<double>(Clock::now() - t).count();
}

struct Args {
    std::string optrid; /* empty: in-process over memq:// */
    std::string url = "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304";
    int threads = 0;
    int points = 2000;
    double rate = 240.0;
    double seconds = 10.0;
    int rounds = 15;
    int capacity_messages = 40;
    bool distorted = false;
};

void usage()
{
    std::printf(
        "usage: optrid_bench [--optrid PATH [--url URL] | --memq] [--threads N] [--points N]\n"
        "                    [--rate HZ] [--seconds S] [--rounds R] [--capacity-messages M]\n"
        "                    [--distorted] [--quick]\n"
        "\n"
        "  --optrid PATH  run this optrid and talk to it over --url (udpm://; run inside a\n"
        "                 private network namespace: optrid_bench.sh does that)\n"
        "  --memq         optrid's loop in this process over memq:// (no sockets)\n"
        "  --threads N    optrid's --threads and the batch call's n_threads (default: CPUs)\n"
        "  --points N     points per message (2000)   --rate HZ   messages/s (240)\n"
        "  --seconds S    length of the fixed-rate run (10)\n"
        "  --rounds R     capacity rounds (15), each of --capacity-messages M (40)\n"
        "  --quick        3 s, 3 rounds\n"
        "  --distorted    the cameras get a lens (k1 -0.21, k2 0.05, p1 1e-3, p2 -5e-4,\n"
        "                 k3 0.01): optrid undistorts, the batch call gets the same points\n"
        "                 already undistorted\n");
}

/* ---- the rig and the messages ----------------------------------------- */

struct Scene {
    double P[3][3][4];
    std::string yaml;
    std::vector<std::vector<double>> x;     /* per message: points * 6, pixels */
    std::vector<std::vector<uint8_t>> body; /* per message: encoded, seq patched later */
    std::vector<std::vector<double>> raw;   /* with a lens: the keypoints sent, points * 6 */
};

void look_at(const double C[3], double R[3][3])
{
    double z[3] = {-C[0], -C[1], -C[2]}, n = std::sqrt(z[0] * z[0] + z[1] * z[1] + z[2] * z[2]);
    for (double &v : z)
        v /= n;
    double x[3] = {-z[2], 0.0, z[0]};
    n = std::hypot(x[0], x[2]);
    x[0] /= n;
    x[2] /= n;
    double y[3] = {z[1] * x[2] - z[2] * x[1], z[2] * x[0] - z[0] * x[2], z[0] * x[1] - z[1] * x[0]};
    for (int c = 0; c < 3; ++c) {
        R[0][c] = x[c];
        R[1][c] = y[c];
        R[2][c] = z[c];
    }
}

/* OpenCV's lens model (k1 k2 p1 p2 k3), forward: an undistorted pixel of
 * K to the raw one. */
const double kLens[5] = {-0.21, 0.05, 1e-3, -5e-4, 0.01};

void distort(const double K[3][3], double u, double v, float out[2])
{
    const double x = (u - K[0][2]) / K[0][0], y = (v - K[1][2]) / K[1][1];
    const double r2 = x * x + y * y, radial = 1 + r2 * (kLens[0] + r2 * (kLens[1] + r2 * kLens[4]));
    const double xd = x * radial + 2 * kLens[2] * x * y + kLens[3] * (r2 + 2 * x * x);
    const double yd = y * radial + kLens[2] * (r2 + 2 * y * y) + 2 * kLens[3] * x * y;
    out[0] = (float)(K[0][0] * xd + K[0][2]);
    out[1] = (float)(K[1][1] * yd + K[1][2]);
}

Scene make_scene(int points, int pool, bool distorted)
{
    Scene s;
    char buf[256];
    s.yaml = "%YAML:1.0\n---\nrigs:\n  - name: bench\n    cameras:\n";
    const double K[3][3] = {{800, 0, 500}, {0, 800, 400}, {0, 0, 1}};
    for (int k = 0; k < 3; ++k) {
        const double a = (-25.0 + 25.0 * k) * M_PI / 180.0;
        const double C[3] = {5.0 * std::sin(a), 0.3 * (k - 1), -5.0 * std::cos(a)};
        double R[3][3], t[3];
        look_at(C, R);
        for (int r = 0; r < 3; ++r)
            t[r] = -(R[r][0] * C[0] + R[r][1] * C[1] + R[r][2] * C[2]);
        for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 4; ++c) {
                double v = 0;
                for (int j = 0; j < 3; ++j)
                    v += K[r][j] * (c < 3 ? R[j][c] : t[j]);
                s.P[k][r][c] = v;
            }
        s.yaml += "      - name: c" + std::to_string(k) + "\n";
        if (distorted) {
            auto list = [&buf](const char *key, const double *v, int n) {
                std::string out = std::string("        ") + key + ": [";
                for (int i = 0; i < n; ++i) {
                    std::snprintf(buf, sizeof buf, "%s%.17g", i ? ", " : " ", v[i]);
                    out += buf;
                }
                return out + " ]\n";
            };
            s.yaml += list("K", &K[0][0], 9) + list("R", &R[0][0], 9) + list("t", t, 3) +
                      list("D", kLens, 5);
        } else {
            s.yaml += "        P: [";
            for (int i = 0; i < 12; ++i) {
                std::snprintf(buf, sizeof buf, "%s%.17g", i ? ", " : " ", s.P[k][i / 4][i % 4]);
                s.yaml += buf;
            }
            s.yaml += " ]\n";
        }
    }
    /* A portable LCG: the same points on every machine. */
    uint64_t state = 12345;
    auto uniform = [&state] {
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        return (double)(state >> 11) * (1.0 / 9007199254740992.0);
    };
    auto normal = [&uniform] {
        double u = uniform(), v = uniform();
        return std::sqrt(-2.0 * std::log(u + 1e-300)) * std::cos(2.0 * M_PI * v);
    };
    for (int m = 0; m < pool; ++m) {
        std::vector<double> x((size_t)points * 6);
        std::vector<float> flat((size_t)points * 6);
        for (int i = 0; i < points; ++i) {
            const double X[3] = {3.0 * uniform() - 1.5, 2.4 * uniform() - 1.2,
                                 2.0 * uniform() - 1.0};
            for (int k = 0; k < 3; ++k) {
                double h[3];
                for (int r = 0; r < 3; ++r)
                    h[r] = s.P[k][r][0] * X[0] + s.P[k][r][1] * X[1] + s.P[k][r][2] * X[2] +
                           s.P[k][r][3];
                /* The same float values go to optrid and to the batch call
                 * (with a lens: optrid gets them distorted, and undistorts
                 * them back). */
                float und[2];
                for (int c = 0; c < 2; ++c) {
                    und[c] = (float)(h[c] / h[2] + normal());
                    x[(size_t)(i * 6 + 2 * k + c)] = (double)und[c];
                }
                if (distorted)
                    distort(K, und[0], und[1], &flat[(size_t)(i * 6 + 2 * k)]);
                else
                    for (int c = 0; c < 2; ++c)
                        flat[(size_t)(i * 6 + 2 * k + c)] = und[c];
            }
        }
        std::vector<float *> views((size_t)points * 3);
        std::vector<float **> rows((size_t)points);
        std::vector<int64_t> ids((size_t)points);
        for (int i = 0; i < points; ++i) {
            for (int k = 0; k < 3; ++k)
                views[(size_t)(i * 3 + k)] = &flat[(size_t)(i * 6 + 2 * k)];
            rows[(size_t)i] = &views[(size_t)(i * 3)];
            ids[(size_t)i] = i;
        }
        optri_keypoint_triplets_t msg = {};
        msg.rig = const_cast<char *>("bench");
        msg.cameras[0] = 0;
        msg.cameras[1] = 1;
        msg.cameras[2] = 2;
        msg.num_points = points;
        msg.point_id = ids.data();
        msg.uv = rows.data();
        std::vector<uint8_t> b((size_t)optri_keypoint_triplets_t_encoded_size(&msg));
        optri_keypoint_triplets_t_encode(b.data(), 0, (int)b.size(), &msg);
        s.x.push_back(std::move(x));
        s.body.push_back(std::move(b));
        if (distorted)
            s.raw.emplace_back(flat.begin(), flat.end());
    }
    return s;
}

/* seq lives at bytes 16..23 of an encoded keypoint_triplets_t. */
void set_seq(std::vector<uint8_t> &b, int64_t seq)
{
    for (int i = 0; i < 8; ++i)
        b[16 + (size_t)i] = (uint8_t)((uint64_t)seq >> (56 - 8 * i));
}

/* ---- answers ------------------------------------------------------------ */

struct Collector {
    std::mutex mutex;
    std::vector<double> arrival;  /* per seq: seconds since t0, or -1 */
    std::vector<int32_t> latency; /* per seq: optrid's latency_us */
    std::vector<int32_t> points;
    std::atomic<int64_t> count{0}, bad{0}, not_ok{0};
    Clock::time_point t0 = Clock::now();

    void reset(size_t n)
    {
        std::lock_guard<std::mutex> l(mutex);
        arrival.assign(n, -1.0);
        latency.assign(n, 0);
        points.assign(n, 0);
        count = 0;
    }
};

void on_answer(const lcm_recv_buf_t *rbuf, const char *, void *user)
{
    auto *c = static_cast<Collector *>(user);
    optrid::Points3dView v;
    std::string why;
    if (!optrid::parse_points3d(static_cast<const uint8_t *>(rbuf->data), rbuf->data_size, &v,
                                &why)) {
        c->bad++;
        return;
    }
    const double t = seconds_since(c->t0);
    std::lock_guard<std::mutex> l(c->mutex);
    if (v.seq < 0 || (size_t)v.seq >= c->arrival.size() || c->arrival[(size_t)v.seq] >= 0) {
        c->bad++;
        return;
    }
    c->arrival[(size_t)v.seq] = t;
    c->latency[(size_t)v.seq] = v.latency_us;
    c->points[(size_t)v.seq] = v.num_points;
    if (v.message_status != 0)
        c->not_ok++;
    c->count++;
}

double percentile(std::vector<double> v, double q)
{
    if (v.empty())
        return NAN;
    std::sort(v.begin(), v.end());
    return v[(size_t)(q * (double)(v.size() - 1) + 0.5)];
}

double median(std::vector<double> v)
{
    return percentile(std::move(v), 0.5);
}

/* ---- the daemon ------------------------------------------------------- */

struct Daemon {
    pid_t pid = -1;   /* a process ... */
    std::thread loop; /* ... or the loop in this process */
    int stop_pipe[2] = {-1, -1};
    int rc = 0;
};

/* ---- the raw batch peer ------------------------------------------------ */

/* CPU seconds of this process (all its threads, the batch call's too). */
double process_cpu()
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* CPU seconds of process pid so far (utime + stime of /proc/pid/stat). */
double pid_cpu(pid_t pid)
{
    char path[64];
    std::snprintf(path, sizeof path, "/proc/%d/stat", (int)pid);
    FILE *fp = std::fopen(path, "r");
    if (!fp)
        return NAN;
    char buf[2048];
    size_t n = std::fread(buf, 1, sizeof buf - 1, fp);
    std::fclose(fp);
    buf[n] = 0;
    /* Fields after the ")" that ends the command name: state is field 3,
     * utime field 14, stime field 15. */
    const char *p = std::strrchr(buf, ')');
    if (!p)
        return NAN;
    unsigned long long ut = 0, st = 0;
    int field = 2;
    for (const char *q = p + 1; *q && field < 15; ++q)
        if (*q == ' ') {
            ++field;
            if (field == 14)
                ut = std::strtoull(q + 1, nullptr, 10);
            else if (field == 15)
                st = std::strtoull(q + 1, nullptr, 10);
        }
    return (double)(ut + st) / (double)sysconf(_SC_CLK_TCK);
}

/* optri_rig_triangulate_batch over messages [0, m): the wall time of each
 * call in *per_message, the process CPU time of all of them returned. */
double raw_batch(const Scene &s, const optri_rig_t &rig, int threads, int m,
                 std::vector<optri_result_t> &res, std::vector<double> *per_message)
{
    optri_options_t opt = optri_options_default();
    opt.n_threads = threads;
    const size_t n = s.x[0].size() / 6;
    res.resize(n);
    const double cpu = process_cpu();
    for (int i = 0; i < m; ++i) {
        const auto ti = Clock::now();
        optri_rig_triangulate_batch(
            &rig, &opt, n, reinterpret_cast<const double(*)[2]>(s.x[(size_t)i % s.x.size()].data()),
            res.data());
        if (per_message)
            per_message->push_back(seconds_since(ti));
    }
    return process_cpu() - cpu;
}

} // namespace

/* ---- undistortion, optrid against OpenCV (--distorted) --------------- */

struct UndistortTimes {
    double optrid_ns = 0, opencv_ns = 0, ratio = 0; /* per keypoint; medians */
};

/* sets: lists of raw keypoints (x, y interleaved), each timed as one call. */
UndistortTimes undistort_bench(const std::vector<std::vector<double>> &sets)
{
    optrid::Camera cam;
    cam.has_K = true;
    const double K[3][3] = {{800, 0, 500}, {0, 800, 400}, {0, 0, 1}};
    std::memcpy(cam.K, K, sizeof K);
    cam.D.assign(kLens, kLens + 5);
    const cv::Matx33d Kcv(&K[0][0]);
    const cv::Mat D(1, 5, CV_64F, const_cast<double *>(kLens));
    const cv::TermCriteria criteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 1000, 1e-8);
    std::vector<double> t_optrid, t_opencv, ratio;
    std::vector<double> pts;
    std::vector<uint8_t> failed;
    std::vector<cv::Point2d> in, out;
    for (int r = 0; r < 15; ++r) {
        double a = 0, b = 0;
        size_t n = 0;
        for (const std::vector<double> &raw : sets) {
            const size_t kp = raw.size() / 2;
            pts = raw;
            failed.assign(kp, 0);
            auto t0 = Clock::now();
            optrid::undistort_in_place(cam, reinterpret_cast<double(*)[2]>(pts.data()), kp, 1,
                                       failed.data());
            a += seconds_since(t0);
            in.resize(kp);
            for (size_t i = 0; i < kp; ++i)
                in[i] = cv::Point2d(raw[2 * i], raw[2 * i + 1]);
            t0 = Clock::now();
            cv::undistortPoints(in, out, Kcv, D, cv::noArray(), Kcv, criteria);
            b += seconds_since(t0);
            n += kp;
        }
        t_optrid.push_back(a / (double)n * 1e9);
        t_opencv.push_back(b / (double)n * 1e9);
        ratio.push_back(b / a);
    }
    return {median(t_optrid), median(t_opencv), median(ratio)};
}

int main(int argc, char **argv)
{
    Args a;
    bool memq = false;
    static const struct option opts[] = {{"optrid", required_argument, nullptr, 'o'},
                                         {"url", required_argument, nullptr, 'u'},
                                         {"memq", no_argument, nullptr, 'm'},
                                         {"threads", required_argument, nullptr, 't'},
                                         {"points", required_argument, nullptr, 'p'},
                                         {"rate", required_argument, nullptr, 'r'},
                                         {"seconds", required_argument, nullptr, 's'},
                                         {"rounds", required_argument, nullptr, 'R'},
                                         {"capacity-messages", required_argument, nullptr, 'M'},
                                         {"quick", no_argument, nullptr, 'q'},
                                         {"distorted", no_argument, nullptr, 'd'},
                                         {"help", no_argument, nullptr, 'h'},
                                         {nullptr, 0, nullptr, 0}};
    int c;
    while ((c = getopt_long(argc, argv, "h", opts, nullptr)) != -1) {
        switch (c) {
        case 'o':
            a.optrid = optarg;
            break;
        case 'u':
            a.url = optarg;
            break;
        case 'm':
            memq = true;
            break;
        case 't':
            a.threads = std::atoi(optarg);
            break;
        case 'p':
            a.points = std::atoi(optarg);
            break;
        case 'r':
            a.rate = std::atof(optarg);
            break;
        case 's':
            a.seconds = std::atof(optarg);
            break;
        case 'R':
            a.rounds = std::atoi(optarg);
            break;
        case 'M':
            a.capacity_messages = std::atoi(optarg);
            break;
        case 'q':
            a.seconds = 3;
            a.rounds = 3;
            a.capacity_messages = 40;
            break;
        case 'd':
            a.distorted = true;
            break;
        case 'h':
            usage();
            return 0;
        default:
            usage();
            return 1;
        }
    }
    if (a.threads <= 0)
        a.threads = (int)std::max(1L, sysconf(_SC_NPROCESSORS_ONLN));
    if ((a.optrid.empty() && !memq) || a.points < 1 || a.rate <= 0 || a.seconds <= 0 ||
        a.rounds < 1 || a.capacity_messages < 1) {
        usage();
        return 1;
    }
    const optri_bench::Machine mach = optri_bench::read_machine();
    std::printf("## optrid: %d-point messages, %d thread%s, %s, %s\n\n", a.points, a.threads,
                a.threads == 1 ? "" : "s",
                a.distorted ? "three cameras with lens distortion" : "three pinhole cameras",
                memq ? "in-process over memq:// (no sockets)"
                     : "optrid process over udpm:// (private network namespace)");
    std::printf("machine: %s, %d cores, load average %s\n\n", mach.cpu_model.c_str(), mach.cores,
                optri_bench::load_average().c_str());

    Scene scene = make_scene(a.points, 16, a.distorted);
    UndistortTimes und, und_image;
    if (a.distorted) {
        und = undistort_bench(scene.raw);
        /* Every 4th pixel of the 1000 x 800 image, corners included, in
         * messages' worth of keypoints. */
        std::vector<std::vector<double>> grid(1);
        for (int y = 0; y <= 800; y += 4)
            for (int x = 0; x <= 1000; x += 4) {
                if (grid.back().size() == (size_t)a.points * 6)
                    grid.emplace_back();
                grid.back().push_back(x);
                grid.back().push_back(y);
            }
        und_image = undistort_bench(grid);
    }
    optri_rig_t rig;
    optri_rig_init(&rig, 3, (const double(*)[3][4])scene.P, OPTRI_DEFAULT_F0);

    char dir[] = "/tmp/optrid_bench.XXXXXX";
    if (!mkdtemp(dir)) {
        std::perror("mkdtemp");
        return 1;
    }
    const std::string config = std::string(dir) + "/rig.yaml";
    {
        FILE *fp = std::fopen(config.c_str(), "w");
        std::fputs(scene.yaml.c_str(), fp);
        std::fclose(fp);
    }

    lcm_t *lcm = lcm_create(memq ? "memq://" : a.url.c_str());
    if (!lcm) {
        std::fprintf(stderr, "optrid_bench: cannot open LCM\n");
        return 1;
    }
    Collector col;
    lcm_subscription_t *sub = lcm_subscribe(lcm, "OPTRI_POINTS_bench", on_answer, &col);
    lcm_subscription_set_queue_capacity(sub, 0);
    std::atomic<int64_t> statuses{0};
    lcm_subscribe(
        lcm, "OPTRI_STATUS",
        [](const lcm_recv_buf_t *, const char *, void *u) {
            ++*static_cast<std::atomic<int64_t> *>(u);
        },
        &statuses);

    Daemon d;
    std::atomic<bool> handling{true};
    std::thread handler_thread;
    if (memq) {
        optrid::Calibration cal;
        std::string error;
        if (!optrid::load_calibration_file(config, &cal, &error)) {
            std::fprintf(stderr, "%s\n", error.c_str());
            return 1;
        }
        if (pipe(d.stop_pipe) != 0)
            return 1;
        optrid::LoopConfig lc;
        lc.threads = a.threads;
        lc.verbose = false;
        lc.status_period_s = 1.0;
        d.loop = std::thread([&, lc, cal]() mutable {
            d.rc = optrid::run_loop(lc, optrid::HandlerConfig(),
                                    std::make_shared<const optrid::Calibration>(std::move(cal)),
                                    lcm, lcm, d.stop_pipe[0]);
        });
    } else {
        d.pid = fork();
        if (d.pid == 0) {
            const std::string threads = std::to_string(a.threads);
            execl(a.optrid.c_str(), a.optrid.c_str(), "--config", config.c_str(), "--lcm-url",
                  a.url.c_str(), "--threads", threads.c_str(), "--queue", "64", "--quiet",
                  "--status-period", "0.5", (char *)nullptr);
            std::perror("exec optrid");
            _exit(127);
        }
        handler_thread = std::thread([&] {
            while (handling)
                lcm_handle_timeout(lcm, 50);
        });
    }
    /* optrid listens once it publishes a status. */
    const auto wait_start = Clock::now();
    while (statuses == 0 && seconds_since(wait_start) < 30)
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (statuses == 0) {
        std::fprintf(stderr, "optrid_bench: no status from optrid in 30 s\n");
        return 1;
    }

    std::vector<optri_result_t> res;
    std::vector<double> one_message;
    raw_batch(scene, rig, a.threads, 20, res, nullptr); /* warm-up */
    raw_batch(scene, rig, a.threads, 200, res, &one_message);
    const double batch_one = median(one_message);

    /* ---- fixed rate ---- */
    const int n_rate = (int)(a.rate * a.seconds);
    col.reset((size_t)n_rate);
    std::vector<double> sent((size_t)n_rate);
    std::vector<uint8_t> msg;
    col.t0 = Clock::now();
    for (int i = 0; i < n_rate; ++i) {
        const double due = i / a.rate;
        double now;
        while ((now = seconds_since(col.t0)) < due)
            std::this_thread::sleep_for(std::chrono::duration<double>(std::min(due - now, 0.002)));
        msg = scene.body[(size_t)i % scene.body.size()];
        set_seq(msg, i);
        sent[(size_t)i] = seconds_since(col.t0);
        lcm_publish(lcm, "OPTRI_TRIPLETS_bench", msg.data(), (unsigned)msg.size());
    }
    const double send_end = seconds_since(col.t0);
    const auto wait_t = Clock::now();
    while (col.count < n_rate && seconds_since(wait_t) < 30)
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    std::vector<double> e2e, inside;
    double last = 0;
    int64_t answered_points = 0;
    {
        std::lock_guard<std::mutex> l(col.mutex);
        for (int i = 0; i < n_rate; ++i)
            if (col.arrival[(size_t)i] >= 0) {
                e2e.push_back(col.arrival[(size_t)i] - sent[(size_t)i]);
                inside.push_back(col.latency[(size_t)i] * 1e-6);
                last = std::max(last, col.arrival[(size_t)i]);
                answered_points += col.points[(size_t)i];
            }
    }
    const int64_t rate_answered = col.count, rate_not_ok = col.not_ok;
    const double sustained = answered_points / std::max(last, send_end);

    /* ---- capacity, interleaved with the raw batch (see the top) ---- */
    std::vector<double> ratio, ratio_cpu, daemon_pps, raw_pps;
    const int window = 2 * a.threads + 2;
    int64_t seq = n_rate;
    for (int r = 0; r < a.rounds; ++r) {
        std::vector<double> raw_times;
        const double raw_cpu =
            raw_batch(scene, rig, a.threads, a.capacity_messages, res, &raw_times);
        double raw_msg = 0;
        for (double x : raw_times)
            raw_msg += x / (double)raw_times.size();
        col.reset((size_t)(seq + a.capacity_messages));
        col.not_ok = 0;
        const double cpu0 = memq ? NAN : pid_cpu(d.pid);
        const auto t = Clock::now();
        col.t0 = t;
        for (int i = 0; i < a.capacity_messages; ++i) {
            while (i - col.count >= window)
                std::this_thread::sleep_for(std::chrono::microseconds(50));
            msg = scene.body[(size_t)i % scene.body.size()];
            set_seq(msg, seq + i);
            lcm_publish(lcm, "OPTRI_TRIPLETS_bench", msg.data(), (unsigned)msg.size());
        }
        while (col.count < a.capacity_messages && seconds_since(t) < 60)
            std::this_thread::sleep_for(std::chrono::microseconds(100));
        const double daemon_cpu = memq ? NAN : pid_cpu(d.pid) - cpu0;
        std::vector<double> arrivals;
        {
            std::lock_guard<std::mutex> l(col.mutex);
            for (int i = 0; i < a.capacity_messages; ++i)
                if (col.arrival[(size_t)(seq + i)] >= 0)
                    arrivals.push_back(col.arrival[(size_t)(seq + i)]);
        }
        std::sort(arrivals.begin(), arrivals.end());
        /* From the first answer to the last: the pipeline's fill is not
         * counted, and the same mean per message as for the raw calls. */
        const double daemon_msg = arrivals.size() > 1 ? (arrivals.back() - arrivals.front()) /
                                                            (double)(arrivals.size() - 1)
                                                      : NAN;
        seq += a.capacity_messages;
        daemon_pps.push_back(a.points / daemon_msg);
        raw_pps.push_back(a.points / raw_msg);
        ratio.push_back(raw_msg / daemon_msg);
        ratio_cpu.push_back(raw_cpu / daemon_cpu);
        if (col.not_ok)
            std::printf("(round %d: %lld answers were not ok)\n", r + 1,
                        (long long)col.not_ok.load());
    }

    /* ---- stop ---- */
    if (memq) {
        char ch = 's';
        if (write(d.stop_pipe[1], &ch, 1) != 1)
            return 1;
        d.loop.join();
    } else {
        kill(d.pid, SIGTERM);
        int st = 0;
        waitpid(d.pid, &st, 0);
        d.rc = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
        handling = false;
        handler_thread.join();
    }
    lcm_destroy(lcm);
    std::remove(config.c_str());
    rmdir(dir);

    const double offered = a.rate * a.points;
    std::printf("| measurement | value |\n|---|---:|\n");
    std::printf("| batch call, one %d-point message, %d thread%s (median of 200) | %.3f ms |\n",
                a.points, a.threads, a.threads == 1 ? "" : "s", batch_one * 1e3);
    std::printf("| offered: %.0f msg/s x %d points | %.0f points/s |\n", a.rate, a.points, offered);
    std::printf("| answered at that rate (%lld of %d messages, %lld not ok) | %.0f points/s |\n",
                (long long)rate_answered, n_rate, (long long)rate_not_ok, sustained);
    std::printf("| latency publish -> answer, p50 / p99 | %.3f / %.3f ms |\n",
                percentile(e2e, 0.5) * 1e3, percentile(e2e, 0.99) * 1e3);
    std::printf("| optrid's latency_us (receipt -> publish), p50 / p99 | %.3f / %.3f ms |\n",
                percentile(inside, 0.5) * 1e3, percentile(inside, 0.99) * 1e3);
    std::printf("| capacity: optrid, window %d (median of %d rounds) | %.0f points/s |\n", window,
                a.rounds, median(daemon_pps));
    std::printf("| capacity: raw batch, same points, n_threads = %d | %.0f points/s |\n", a.threads,
                median(raw_pps));
    if (!memq)
        std::printf("| CPU per message: raw batch / optrid (median of rounds) | %.2f |\n",
                    median(ratio_cpu));
    if (a.distorted)
        std::printf("| undistortion to 1e-8 px, one thread: optrid / cv::undistortPoints, per "
                    "keypoint (median of 15) | %.0f / %.0f ns (OpenCV %.2f x) |\n",
                    und.optrid_ns, und.opencv_ns, und.ratio);
    if (a.distorted)
        std::printf("| the same, every 4th pixel of the image | %.0f / %.0f ns (OpenCV %.2f x) |\n",
                    und_image.optrid_ns, und_image.opencv_ns, und_image.ratio);
    std::printf("\n| target (issue 8) | this run | |\n|---|---:|---|\n");
    const double r_med = median(ratio);
    const double lat_ratio = percentile(e2e, 0.5) / batch_one;
    std::printf("| capacity optrid / raw batch >= 0.8 | %.2f (rounds %.2f .. %.2f) | %s |\n", r_med,
                *std::min_element(ratio.begin(), ratio.end()),
                *std::max_element(ratio.begin(), ratio.end()), r_med >= 0.8 ? "PASS" : "FAIL");
    std::printf("| p50 latency <= 1.5 x batch time of one message | %.2f | %s |\n", lat_ratio,
                lat_ratio <= 1.5 ? "PASS" : "FAIL");
    std::printf("\noptrid exit status %d; load average after: %s\n", d.rc,
                optri_bench::load_average().c_str());
    return d.rc == 0 ? 0 : 1;
}
