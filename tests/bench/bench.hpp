/*
 * bench.hpp -- the two parts of optri_bench: synthetic points (the issue's
 * targets) and the Oxford Model House tracks (real data).
 */
#ifndef OPTRI_BENCH_BENCH_HPP
#define OPTRI_BENCH_BENCH_HPP

#include <cstddef>
#include <string>

namespace optri_bench
{

struct Options {
    size_t points = 100000;      // synthetic points per contender run
    size_t slow_points = 10000;  // OPTRI_SOLVER_PAPER and _NORMAL: 10-40x slower, fewer points
    int reps = 7;                // timed repetitions (after one warm-up)
    double sigma = 1.0;          // pixel noise, per coordinate
    size_t house_points = 30000; // house observations per timed run (tracks x calls)
    size_t nview_points = 25000; // points of the N-view part, per view count
    std::string house_dir;       // empty: skip the house part
    std::string only;            // empty: every part; else synthetic, nview or house
    bool strict = false;         // exit status 1 when a target fails
};

/* Runs, prints and returns the number of targets that failed. */
int run_synthetic(const Options &o);

/* Runs and prints the N-view part (2 .. 16 views, full and partial tracks,
 * optimal and linear, beside cv::triangulatePoints); returns the number of
 * targets that failed. */
int run_nview(const Options &o);

/* Runs and prints the robust-track part (issue 17): detection per outlier
 * size and N, false rejections, cost against the call without a rule. */
int run_robust(const Options &o);

/* Runs and prints the Model House part; false (after a message) if the
 * data cannot be read. */
bool run_house(const Options &o);

} // namespace optri_bench

#endif
