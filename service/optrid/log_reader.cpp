/*
 * log_reader.cpp -- LCM event logs, bounded and with offsets.
 */
#include "log_reader.hpp"

#include <algorithm>
#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace optrid
{

namespace
{

constexpr uint8_t kSync[4] = {0xED, 0xA1, 0xDA, 0x01};
constexpr int64_t kHeaderBytes = 4 + 8 + 8 + 4 + 4;
/* LCM's own bound on a channel name in a log (eventlog.c). */
constexpr int32_t kMaxChannelBytes = 999;
/* Damage records kept (each costs a string); the count goes on. */
constexpr size_t kMaxDamages = 1000;

int64_t be64(const uint8_t *p)
{
    uint64_t v = 0;
    for (int i = 0; i < 8; ++i)
        v = v << 8 | p[i];
    return (int64_t)v;
}

int32_t be32(const uint8_t *p)
{
    return (int32_t)((uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3]);
}

} // namespace

LogReader::~LogReader()
{
    if (fd_ >= 0)
        close(fd_);
}

bool LogReader::open(const std::string &path, std::string *error)
{
    path_ = path;
    fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0) {
        *error = path + ": " + std::strerror(errno);
        return false;
    }
    struct stat sb;
    if (fstat(fd_, &sb) != 0 || !S_ISREG(sb.st_mode)) {
        *error = path + ": not a regular file";
        return false;
    }
    size_ = (int64_t)sb.st_size;
    return true;
}

bool LogReader::read_at(int64_t at, void *buf, size_t n)
{
    uint8_t *p = static_cast<uint8_t *>(buf);
    while (n > 0) {
        ssize_t got = pread(fd_, p, n, (off_t)at);
        if (got < 0 && errno == EINTR)
            continue;
        if (got <= 0)
            return false;
        p += got, at += got, n -= (size_t)got;
    }
    return true;
}

bool LogReader::header_at(int64_t at, Header *h, std::string *why)
{
    uint8_t b[kHeaderBytes];
    const int64_t left = size_ - at;
    if (left < 4 || !read_at(at, b, 4) || std::memcmp(b, kSync, 4) != 0) {
        *why = "no sync word at byte " + std::to_string(at);
        return false;
    }
    if (left < kHeaderBytes || !read_at(at, b, kHeaderBytes)) {
        *why = "the file ends inside the header of the event at byte " + std::to_string(at) +
               " (" + std::to_string(left) + " of its " + std::to_string(kHeaderBytes) + " bytes)";
        return false;
    }
    h->eventnum = be64(b + 4);
    h->timestamp = be64(b + 12);
    h->channel_bytes = be32(b + 20);
    h->data_bytes = be32(b + 24);
    if (h->channel_bytes < 1 || h->channel_bytes > kMaxChannelBytes) {
        *why = "the event at byte " + std::to_string(at) + " has a channel length of " +
               std::to_string(h->channel_bytes) + " (1 .. " + std::to_string(kMaxChannelBytes) +
               ")";
        return false;
    }
    const int64_t end = at + kHeaderBytes + h->channel_bytes + (int64_t)h->data_bytes;
    if (h->data_bytes < 0 || end > size_) {
        *why = "the event at byte " + std::to_string(at) + " claims " +
               std::to_string(h->data_bytes) + " bytes of data, but the file holds " +
               std::to_string(std::max<int64_t>(0, left - kHeaderBytes - h->channel_bytes)) +
               " after its header";
        return false;
    }
    return true;
}

bool LogReader::event_at(int64_t at, LogEvent *ev, std::string *why)
{
    Header h;
    if (!header_at(at, &h, why))
        return false;
    ev->offset = at;
    ev->eventnum = h.eventnum;
    ev->timestamp = h.timestamp;
    ev->channel.resize((size_t)h.channel_bytes);
    ev->data.resize((size_t)h.data_bytes);
    if (!read_at(at + kHeaderBytes, &ev->channel[0], ev->channel.size()) ||
        (h.data_bytes > 0 &&
         !read_at(at + kHeaderBytes + h.channel_bytes, ev->data.data(), ev->data.size()))) {
        *why = "cannot read the event at byte " + std::to_string(at) + ": " + std::strerror(errno);
        return false;
    }
    return true;
}

int64_t LogReader::resync(int64_t from)
{
    uint8_t buf[65536];
    for (int64_t at = from; at + 4 <= size_;) {
        const size_t n = (size_t)std::min<int64_t>((int64_t)sizeof buf, size_ - at);
        if (!read_at(at, buf, n))
            return -1;
        for (size_t i = 0; i + 4 <= n; ++i) {
            if (buf[i] != kSync[0] || std::memcmp(buf + i, kSync, 4) != 0)
                continue;
            Header h;
            std::string why;
            if (header_at(at + (int64_t)i, &h, &why))
                return at + (int64_t)i;
        }
        /* The last 3 bytes may start a sync word that continues. */
        at += n < 4 ? (int64_t)n : (int64_t)n - 3;
    }
    return -1;
}

void LogReader::damaged(int64_t at, int64_t resumed, const std::string &what)
{
    damage_count_++;
    if (damages_.size() >= kMaxDamages)
        return;
    LogDamage d;
    d.offset = at;
    d.resumed_at = resumed;
    d.events_before = events_;
    d.what = what;
    damages_.push_back(std::move(d));
}

bool LogReader::next(LogEvent *ev)
{
    while (!ended_) {
        if (pos_ >= size_) {
            ended_ = true;
            break;
        }
        std::string why;
        if (event_at(pos_, ev, &why)) {
            pos_ += kHeaderBytes + (int64_t)ev->channel.size() + (int64_t)ev->data.size();
            events_++;
            return true;
        }
        const int64_t q = resync(pos_ + 1);
        damaged(pos_, q, why);
        if (q < 0) {
            ended_ = true;
            break;
        }
        pos_ = q;
    }
    return false;
}

} // namespace optrid
