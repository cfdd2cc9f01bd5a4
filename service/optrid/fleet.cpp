/*
 * fleet.cpp -- overlapping daemons.
 */
#include "fleet.hpp"

#include <algorithm>

namespace optrid
{

namespace
{

/* Silent this long (and 5 of its own intervals): gone without a last
 * status (killed, or its host went away). */
constexpr int64_t kMinSilenceUs = 5000000;

} // namespace

void Fleet::forget(const std::string &daemon)
{
    others_.erase(daemon);
    /* A daemon that comes back under the same id is warned about again. */
    for (auto it = warned_.begin(); it != warned_.end();)
        it = it->first == daemon ? warned_.erase(it) : std::next(it);
}

void Fleet::on_status(const StatusSummary &s, int64_t now)
{
    if (s.daemon == self_ || s.daemon.empty())
        return;
    if (s.exiting) {
        forget(s.daemon);
        return;
    }
    auto it = others_.find(s.daemon);
    if (it == others_.end()) {
        if (others_.size() >= kMaxOthers)
            return;
        it = others_.emplace(s.daemon, Other()).first;
    }
    Other &o = it->second;
    o.last_us = now;
    o.interval_us = s.interval_us;
    for (const std::string &ch : s.channels)
        if (o.channels.size() < kMaxChannels)
            o.channels.insert(ch);
}

std::vector<Overlap> Fleet::overlaps(const std::set<std::string> &own, int64_t now,
                                     std::vector<Overlap> *fresh)
{
    std::vector<Overlap> out;
    fresh->clear();
    for (auto it = others_.begin(); it != others_.end();) {
        const Other &o = it->second;
        const int64_t silence = std::max(kMinSilenceUs, 5 * o.interval_us);
        if (now - o.last_us > silence) {
            const std::string gone = (it++)->first;
            forget(gone);
            continue;
        }
        for (const std::string &ch : o.channels) {
            if (!own.count(ch))
                continue;
            out.push_back(Overlap{it->first, ch});
            if (warned_.insert({it->first, ch}).second)
                fresh->push_back(out.back());
        }
        ++it;
    }
    return out;
}

} // namespace optrid
