/*
 * log_reader.hpp -- optrid's offline input: an LCM event log, read with
 * every byte accounted for.
 *
 * The format is LCM's (lcm/eventlog.c): events back to back, each
 *
 *     uint32 sync word 0xEDA1DA01, int64 event number, int64 timestamp (us),
 *     int32 channel length, int32 data length, the channel, the data
 *
 * all big-endian.  LCM's own reader (the file:// provider) skips bytes that
 * are not a sync word without a word, allocates whatever a length field
 * says, and ends at the first event it cannot read: a damaged log ends the
 * run early and looks like a short one.  This reader checks each length
 * against the bytes the file holds before it allocates, and reports every
 * place where the file is not a sequence of whole events, by byte offset:
 *
 *   - bytes that are not a sync word where an event must start: skipped to
 *     the next sync word that starts a whole event, and said;
 *   - an event whose lengths run past the end of the file: skipped the same
 *     way when a whole event follows (a broken length field), else the file
 *     is cut there;
 *   - a file that ends inside an event's header.
 *
 * The caller decides what damage means (optrid: a non-zero exit status).
 */
#ifndef OPTRID_LOG_READER_HPP
#define OPTRID_LOG_READER_HPP

#include <cstdint>
#include <string>
#include <vector>

namespace optrid
{

struct LogEvent {
    int64_t offset = 0; /* of its sync word */
    int64_t eventnum = 0;
    int64_t timestamp = 0; /* microseconds, as recorded */
    std::string channel;
    std::vector<uint8_t> data;
};

/* One place where the file is not a sequence of whole events. */
struct LogDamage {
    int64_t offset = 0;        /* where the damage starts */
    int64_t resumed_at = -1;   /* the next whole event, or -1: nothing after it was read */
    int64_t events_before = 0; /* whole events before this place */
    std::string what;          /* e.g. "bytes 120..135 are not an event (no sync word)" */
};

class LogReader
{
  public:
    LogReader() = default;
    ~LogReader();
    LogReader(const LogReader &) = delete;
    LogReader &operator=(const LogReader &) = delete;

    /* false with *error (names the path) when the file cannot be read. */
    bool open(const std::string &path, std::string *error);

    /* The next whole event; false at the end of the file.  Damage met on
     * the way is added to damages() first. */
    bool next(LogEvent *ev);

    const std::vector<LogDamage> &damages() const { return damages_; }
    int64_t events() const { return events_; }
    int64_t size() const { return size_; }
    int64_t offset() const { return pos_; }

    /* Places of damage; damages() keeps the first 1000 of them. */
    int64_t damage_count() const { return damage_count_; }

  private:
    struct Header {
        int64_t eventnum = 0, timestamp = 0;
        int32_t channel_bytes = 0, data_bytes = 0;
    };
    bool read_at(int64_t at, void *buf, size_t n);
    /* A sync word and an event header at `at` whose event ends within the
     * file; *why says why not. */
    bool header_at(int64_t at, Header *h, std::string *why);
    /* The whole event at `at`. */
    bool event_at(int64_t at, LogEvent *ev, std::string *why);
    /* The offset of the next whole event after `from`, or -1. */
    int64_t resync(int64_t from);
    void damaged(int64_t at, int64_t resumed, const std::string &what);

    int fd_ = -1;
    std::string path_;
    int64_t size_ = 0;
    int64_t pos_ = 0;
    int64_t events_ = 0;
    int64_t damage_count_ = 0;
    bool ended_ = false;
    std::vector<LogDamage> damages_;
};

} // namespace optrid

#endif
