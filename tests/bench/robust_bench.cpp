/*
 * robust_bench.cpp -- robust tracks (issue 17), measured: the share of wrong
 * views found per outlier size and view count, the false rejections with no
 * outlier at the true sigma, and the time per point with and without
 * outliers beside today's call (no rule) on the same points in the same
 * run (medians of interleaved repetitions).  Printed, not asserted: the
 * assertions are tests/lib/robust_test.cpp's.
 */
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <vector>

#include "bench.hpp"
#include "optri/optri.h"
#include "random.h"
#include "scenes.h"

namespace optri_bench
{
namespace
{

using optri_test::Config;
using optri_test::Family;
using optri_test::Rng;

/* n points of one generic N-view rig with sigma px noise; `wrong` views of
 * each point pushed `off` px in a random direction (the views in *truth). */
struct Set {
    optri_rig_t rig;
    std::vector<double> x; // n * N * 2
    std::vector<uint32_t> truth;
    int N = 0;
    size_t n = 0;
};

Set make_set(Rng &rng, int N, size_t n, int wrong, double off, double sigma, Family fam)
{
    Set s;
    s.N = N, s.n = n;
    const Config c = optri_test::random_config(rng, N, fam, sigma, sigma);
    double P[OPTRI_MAX_VIEWS][3][4];
    for (int k = 0; k < N; ++k)
        for (int r = 0; r < 3; ++r)
            for (int col = 0; col < 4; ++col)
                P[k][r][col] = c.P[k](r, col);
    optri_rig_init(&s.rig, N, P, OPTRI_DEFAULT_F0);
    s.x.resize(n * N * 2);
    s.truth.assign(n, 0);
    for (size_t i = 0; i < n; ++i) {
        // A point near the rig's own (forward motion: within its degree of
        // the line of the centres).
        const Eigen::Vector3d X = c.X_true + 0.05 * rng.in_cube(1.0);
        const optri_test::Points2 p = optri_test::noisy_projections(rng, c.P, X, sigma);
        uint32_t w = 0;
        while (__builtin_popcount(w) < wrong)
            w |= 1u << rng.integer(0, N - 1);
        s.truth[i] = w;
        for (int k = 0; k < N; ++k) {
            double u = p[k](0), v = p[k](1);
            if (w >> k & 1u) {
                const double a = rng.uniform(0.0, 2.0 * M_PI);
                u += off * std::cos(a), v += off * std::sin(a);
            }
            s.x[(i * N + k) * 2] = u, s.x[(i * N + k) * 2 + 1] = v;
        }
    }
    return s;
}

optri_options_t rule(double sigma)
{
    optri_options_t o = optri_options_default();
    o.robust = OPTRI_ROBUST_CHI2;
    o.robust_px = sigma;
    o.confidence = 0.999;
    return o;
}

/* The calling thread's CPU seconds: on a shared machine, wall time counts
 * the other builds' turns too. */
double cpu_now()
{
    timespec t;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

double median(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

struct Pair {
    double off, on, ratio; // CPU seconds per point, medians; median of the per-rep ratios
};

/* The batch call without and with the rule on the same points, the two
 * interleaved rep by rep after a warm-up of each; res keeps the rule's. */
Pair time_pair(const Set &s, const optri_options_t &on, int reps, std::vector<optri_result_t> &res)
{
    const optri_options_t off = optri_options_default();
    const double(*x)[2] = reinterpret_cast<const double(*)[2]>(s.x.data());
    std::vector<double> t_off, t_on, ratio;
    for (int r = 0; r <= reps; ++r) {
        double t0 = cpu_now();
        optri_rig_triangulate_batch(&s.rig, &off, s.n, x, res.data());
        const double a = cpu_now() - t0;
        t0 = cpu_now();
        optri_rig_triangulate_batch(&s.rig, &on, s.n, x, res.data());
        const double b = cpu_now() - t0;
        if (r == 0)
            continue; // the warm-up
        t_off.push_back(a / static_cast<double>(s.n));
        t_on.push_back(b / static_cast<double>(s.n));
        ratio.push_back(b / a);
    }
    return Pair{median(t_off), median(t_on), median(ratio)};
}

} // namespace

int run_robust(const Options &o)
{
    const double sigma = o.sigma;
    const size_t n = std::max<size_t>(200, std::min<size_t>(o.nview_points / 5, 5000));
    Rng rng(1717);
    std::printf("\n## Robust tracks (issue 17): chi-square rule, sigma = %g px, confidence "
                "0.999, max_rejected 2, %zu points per row\n\n",
                sigma, n);

    std::printf("Detection: one wrong view, the share of points whose wrong view is the one "
                "rejected (generic rigs; forward motion in the last rows)\n\n");
    const double offs[] = {5, 10, 20, 50, 100, 500};
    const int Ns[] = {3, 4, 6, 8, 12, 16};
    std::printf("| N |");
    for (double off : offs)
        std::printf(" %g px |", off);
    std::printf("\n|---|");
    for (size_t k = 0; k < sizeof offs / sizeof offs[0]; ++k)
        std::printf("---|");
    std::printf("\n");
    std::vector<optri_result_t> res(n);
    for (int fwd = 0; fwd < 2; ++fwd)
        for (int N : Ns) {
            if (N > OPTRI_MAX_VIEWS || (fwd && N != 4 && N != 8))
                continue;
            std::printf("| %d%s |", N, fwd ? " fwd" : "");
            for (double off : offs) {
                const Set s = make_set(rng, N, n, 1, off, sigma,
                                       fwd ? Family::forward_motion : Family::generic);
                const optri_options_t ro = rule(sigma);
                optri_rig_triangulate_batch(&s.rig, &ro, s.n,
                                            reinterpret_cast<const double(*)[2]>(s.x.data()),
                                            res.data());
                size_t hit = 0;
                for (size_t i = 0; i < n; ++i)
                    hit += res[i].status == OPTRI_VIEWS_LEFT_OUT && res[i].rejected == s.truth[i];
                std::printf(" %.1f %% |", 100.0 * static_cast<double>(hit) / n);
            }
            std::printf("\n");
        }

    std::printf("\nFalse rejections (no outlier, true sigma) and CPU time per point, medians of "
                "%d interleaved reps, against today's call (no rule) on the same points "
                "(ratio: the median of the per-rep ratios)\n\n",
                o.reps);
    std::printf("| N | false rejections | no rule, us | rule, no outlier, us | ratio | "
                "rule, one wrong view 50 px, us | ratio |\n|---|---|---|---|---|---|---|\n");
    for (int N : Ns) {
        if (N > OPTRI_MAX_VIEWS)
            continue;
        const Set clean = make_set(rng, N, n * 4, 0, 0.0, sigma, Family::generic);
        std::vector<optri_result_t> r4(clean.n);
        const optri_options_t ro = rule(sigma);
        const Pair c = time_pair(clean, ro, o.reps, r4);
        size_t rejected = 0;
        for (const optri_result_t &r : r4)
            rejected += r.status == OPTRI_VIEWS_LEFT_OUT || r.status == OPTRI_NO_INLIERS;
        const Set bad = make_set(rng, N, n, 1, 50.0, sigma, Family::generic);
        std::vector<optri_result_t> rb(bad.n);
        const Pair b = time_pair(bad, ro, o.reps, rb);
        std::printf("| %d | %.2f %% (%zu of %zu) | %.2f | %.2f | %.3f | %.1f | %.1f |\n", N,
                    100.0 * static_cast<double>(rejected) / clean.n, rejected, clean.n,
                    1e6 * c.off, 1e6 * c.on, c.ratio, 1e6 * b.on, b.ratio);
    }
    return 0;
}

} // namespace optri_bench
