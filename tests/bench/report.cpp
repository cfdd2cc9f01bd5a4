#include "report.hpp"

#include <cstdio>

namespace optri_bench
{

void print_table(const std::vector<Row> &rows, const std::string &group, const std::string &ref_id,
                 const std::string &ref_name)
{
    const double ref = row(rows, ref_id).median;
    std::printf("\n%s\n\n", group.c_str());
    std::printf("| contender | points | median µs/pt | min | max | × %s | CPU µs/pt |\n",
                ref_name.c_str());
    std::printf("|---|---:|---:|---:|---:|---:|---:|\n");
    for (const Row &r : rows) {
        if (r.group != group) {
            continue;
        }
        std::printf("| %s | %zu | %.3f | %.3f | %.3f | %.3f | %.3f |\n", r.label.c_str(), r.points,
                    r.median, r.min, r.max, r.median / ref, r.cpu_median);
    }
}

bool print_target(const std::vector<Row> &rows, const Target &t)
{
    const Row &num = row(rows, t.num), &den = row(rows, t.den);
    const double value = num.median / den.median;
    const bool pass = t.at_most ? value <= t.bound : value >= t.bound;
    std::printf("  %-80s %7.3f  (target %s %-4g) %s", t.what.c_str(), value,
                t.at_most ? "<=" : ">=", t.bound, pass ? "PASS" : "FAIL");
    if (t.cpu_too) {
        std::printf("   [CPU time: %.3f]", num.cpu_median / den.cpu_median);
    }
    std::printf("\n");
    return pass;
}

} // namespace optri_bench
