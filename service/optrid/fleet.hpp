/*
 * fleet.hpp -- the other daemons on the bus, from their statuses.
 *
 * Daemons share a rig fleet by --input regex.  Two whose regexes overlap
 * both answer every message on the common channels, and neither answer
 * looks wrong on its own.  Every daemon publishes the channels it has
 * received on in its status; a daemon that reads the others' statuses
 * sees the overlap as a channel in both lists.  It warns once per (daemon,
 * channel) and lists the overlaps in its own status for as long as the
 * other daemon is heard from.  A daemon that exits (its last status) or
 * falls silent (no status for 5 of its intervals, at least 5 s) is
 * forgotten.
 *
 * Memory is bounded: at most kMaxOthers daemons of kMaxChannels channels.
 */
#ifndef OPTRID_FLEET_HPP
#define OPTRID_FLEET_HPP

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "wire.hpp"

namespace optrid
{

struct Overlap {
    std::string daemon;  /* the other daemon */
    std::string channel; /* an input channel both have answered */
};

class Fleet
{
  public:
    static constexpr size_t kMaxOthers = 64;
    static constexpr size_t kMaxChannels = 1024;

    explicit Fleet(std::string self) : self_(std::move(self)) {}

    /* A status heard on the status channel at `now` (microseconds). */
    void on_status(const StatusSummary &s, int64_t now);

    /* The overlaps with the channels this daemon has answered, among the
     * daemons heard from recently; *fresh gets those not returned before
     * (to warn about once). */
    std::vector<Overlap> overlaps(const std::set<std::string> &own, int64_t now,
                                  std::vector<Overlap> *fresh);

  private:
    void forget(const std::string &daemon);

    struct Other {
        std::set<std::string> channels;
        int64_t last_us = 0;
        int64_t interval_us = 0;
    };
    std::string self_;
    std::map<std::string, Other> others_;
    std::set<std::pair<std::string, std::string>> warned_;
};

} // namespace optrid

#endif
