/*
 * report.hpp -- printing: Markdown tables of per-point times (so that the
 * output can be pasted into the README as it is) and the target
 * ratios with PASS / FAIL.
 */
#ifndef OPTRI_BENCH_REPORT_HPP
#define OPTRI_BENCH_REPORT_HPP

#include <string>
#include <vector>

#include "timing.hpp"

namespace optri_bench
{

/* The rows of one group, with a last column median / median(ref_id). */
void print_table(const std::vector<Row> &rows, const std::string &group, const std::string &ref_id,
                 const std::string &ref_name);

/* A ratio of median per-point times and its bound. */
struct Target {
    std::string what;     // printed
    std::string num, den; // row ids: value = median(num) / median(den)
    double bound;
    bool at_most; // value <= bound, else value >= bound
    bool cpu_too; // also print the ratio of CPU times (one-thread rows only)
};

/* Prints the value (of wall times: that is the target), the bound and
 * PASS / FAIL; returns whether it passed. */
bool print_target(const std::vector<Row> &rows, const Target &t);

} // namespace optri_bench

#endif
