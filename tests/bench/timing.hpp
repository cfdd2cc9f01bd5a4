/*
 * timing.hpp -- interleaved timing of several contenders on the same data.
 *
 * Every repetition runs each contender once, in a fixed order (A B C A B C
 * ...), so that a change of machine load during the run hits every
 * contender alike instead of whichever happened to run last.  One untimed
 * warm-up run of each comes first (page faults on fresh output buffers,
 * instruction cache, OpenCV's lazy initialisation).  Times are
 * std::chrono::steady_clock wall times of a whole call over all points,
 * divided by the point count.  The process CPU time is recorded too: on a
 * machine shared with other work the wall time of a one-thread contender
 * includes the time it waited for a core, its CPU time does not (for a
 * two-thread contender CPU time adds up both threads, so there only the
 * wall time says anything).
 */
#ifndef OPTRI_BENCH_TIMING_HPP
#define OPTRI_BENCH_TIMING_HPP

#include <chrono>
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace optri_bench
{

using Clock = std::chrono::steady_clock;

/* Time stamps inside one run: a contender that does two things (e.g.
 * cv::correctMatches, then cv::triangulatePoints) calls mark() between
 * them, so that one run yields the time of the first step and of both. */
class Laps
{
  public:
    void mark();
    void clear()
    {
        wall_.clear();
        cpu_.clear();
    }
    /* Wall / process CPU seconds between consecutive marks. */
    std::vector<double> wall_intervals() const;
    std::vector<double> cpu_intervals() const;

  private:
    std::vector<Clock::time_point> wall_;
    std::vector<double> cpu_;
};

struct Contender {
    std::string id;    // key for ratios
    std::string label; // printed
    std::string group; // printed table it belongs to
    size_t points = 0; // points per run
    /* Rows for the steps before each mark() the run makes, as {id, label};
     * the whole run is always the row `id`. */
    std::vector<std::pair<std::string, std::string>> steps;
    std::function<void(Laps &)> run;
};

/* Appends a contender to cs; the pointer (valid until the next append)
 * lets the caller add steps. */
inline Contender *add_contender(std::vector<Contender> &cs, const char *group,
                                const std::string &id, const std::string &label, size_t n,
                                std::function<void(Laps &)> run)
{
    Contender c;
    c.id = id;
    c.label = label;
    c.group = group;
    c.points = n;
    c.run = std::move(run);
    cs.push_back(std::move(c));
    return &cs.back();
}

/* Per-point times of one row, microseconds. */
struct Row {
    std::string id, label, group;
    size_t points = 0;
    std::vector<double> us;     // wall, one per repetition
    std::vector<double> cpu_us; // process CPU, one per repetition
    double median = 0.0, min = 0.0, max = 0.0, cpu_median = 0.0;
};

/* Warm-up, then reps interleaved repetitions.  Rows come in contender order,
 * each contender's step rows before its whole-run row. */
std::vector<Row> run_interleaved(const std::vector<Contender> &contenders, int reps);

/* The row with this id; throws std::out_of_range if there is none. */
const Row &row(const std::vector<Row> &rows, const std::string &id);

double median_of(std::vector<double> v);

} // namespace optri_bench

#endif
