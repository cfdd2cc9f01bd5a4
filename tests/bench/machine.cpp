#include "machine.hpp"

#include <fstream>
#include <sstream>

#include <unistd.h>

namespace optri_bench
{

Machine read_machine()
{
    Machine m;
    m.cpu_model = "unknown";
    std::ifstream in("/proc/cpuinfo");
    std::string line;
    while (std::getline(in, line)) {
        if (line.compare(0, 10, "model name") == 0) {
            const size_t colon = line.find(':');
            if (colon != std::string::npos) {
                m.cpu_model = line.substr(line.find_first_not_of(" \t", colon + 1));
            }
            break;
        }
    }
    const long n = sysconf(_SC_NPROCESSORS_ONLN);
    m.cores = n > 0 ? static_cast<int>(n) : 0;
    return m;
}

std::string load_average()
{
    std::ifstream in("/proc/loadavg");
    std::string a, b, c;
    if (!(in >> a >> b >> c)) {
        return "unknown";
    }
    return a + " " + b + " " + c;
}

double load_1min()
{
    std::ifstream in("/proc/loadavg");
    double a = -1.0;
    if (!(in >> a)) {
        return -1.0;
    }
    return a;
}

} // namespace optri_bench
