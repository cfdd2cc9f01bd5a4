/*
 * machine.hpp -- what the benchmark ran on: CPU model, online cores and the
 * load average, read from /proc (Linux).  Timings mean little without them,
 * and a load average above the core count says the numbers are noisy.
 */
#ifndef OPTRI_BENCH_MACHINE_HPP
#define OPTRI_BENCH_MACHINE_HPP

#include <string>

namespace optri_bench
{

struct Machine {
    std::string cpu_model; // "model name" of /proc/cpuinfo, or "unknown"
    int cores = 0;         // online CPUs
};

Machine read_machine();

/* The three load averages (1, 5, 15 minutes) as "a b c", or "unknown". */
std::string load_average();

/* The 1-minute load average, or -1 when it cannot be read. */
double load_1min();

} // namespace optri_bench

#endif
