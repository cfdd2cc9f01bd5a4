#include "timing.hpp"

#include <algorithm>
#include <stdexcept>

#include <time.h>

namespace optri_bench
{

void Laps::mark()
{
    timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    cpu_.push_back(static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec));
    wall_.push_back(Clock::now());
}

std::vector<double> Laps::wall_intervals() const
{
    std::vector<double> s;
    for (size_t i = 1; i < wall_.size(); i++) {
        s.push_back(std::chrono::duration<double>(wall_[i] - wall_[i - 1]).count());
    }
    return s;
}

std::vector<double> Laps::cpu_intervals() const
{
    std::vector<double> s;
    for (size_t i = 1; i < cpu_.size(); i++) {
        s.push_back(cpu_[i] - cpu_[i - 1]);
    }
    return s;
}

double median_of(std::vector<double> v)
{
    if (v.empty()) {
        return 0.0;
    }
    std::sort(v.begin(), v.end());
    const size_t m = v.size() / 2;
    return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

namespace
{

/* Per-point microseconds of each step, then of the whole run. */
std::vector<double> per_point(const std::vector<double> &iv, size_t points)
{
    const double per = 1e6 / static_cast<double>(points);
    std::vector<double> us;
    double total = 0.0;
    for (size_t i = 0; i + 1 < iv.size(); i++) {
        us.push_back(iv[i] * per);
        total += iv[i];
    }
    total += iv.back();
    us.push_back(total * per);
    return us;
}

struct Sample {
    std::vector<double> wall, cpu; // per step, then the whole run
};

Sample time_once(const Contender &c, Laps &laps)
{
    laps.clear();
    laps.mark();
    c.run(laps);
    laps.mark();
    const std::vector<double> iv = laps.wall_intervals();
    if (iv.size() != c.steps.size() + 1) {
        throw std::logic_error(c.id + ": run made " + std::to_string(iv.size() - 1) +
                               " marks, expected " + std::to_string(c.steps.size()));
    }
    return {per_point(iv, c.points), per_point(laps.cpu_intervals(), c.points)};
}

} // namespace

std::vector<Row> run_interleaved(const std::vector<Contender> &contenders, int reps)
{
    Laps laps;
    for (const Contender &c : contenders) {
        time_once(c, laps); // warm-up, not recorded
    }
    std::vector<std::vector<Sample>> us(contenders.size()); // [contender][rep]
    for (int r = 0; r < reps; r++) {
        for (size_t c = 0; c < contenders.size(); c++) {
            us[c].push_back(time_once(contenders[c], laps));
        }
    }
    std::vector<Row> rows;
    for (size_t c = 0; c < contenders.size(); c++) {
        const Contender &k = contenders[c];
        for (size_t s = 0; s <= k.steps.size(); s++) {
            Row row;
            row.id = s < k.steps.size() ? k.steps[s].first : k.id;
            row.label = s < k.steps.size() ? k.steps[s].second : k.label;
            row.group = k.group;
            row.points = k.points;
            for (int r = 0; r < reps; r++) {
                row.us.push_back(us[c][r].wall[s]);
                row.cpu_us.push_back(us[c][r].cpu[s]);
            }
            row.median = median_of(row.us);
            row.cpu_median = median_of(row.cpu_us);
            row.min = *std::min_element(row.us.begin(), row.us.end());
            row.max = *std::max_element(row.us.begin(), row.us.end());
            rows.push_back(row);
        }
    }
    return rows;
}

const Row &row(const std::vector<Row> &rows, const std::string &id)
{
    for (const Row &r : rows) {
        if (r.id == id) {
            return r;
        }
    }
    throw std::out_of_range("no benchmark row " + id);
}

} // namespace optri_bench
