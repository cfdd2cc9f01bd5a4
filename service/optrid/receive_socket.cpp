/*
 * receive_socket.cpp -- the udpm:// socket buffer and the kernel's drop
 * counter.
 */
#include "receive_socket.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include <dirent.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

namespace optrid
{

const char *const kLcmDefaultUrl = "udpm://239.255.76.67:7667?ttl=0";

namespace
{

/* A 2000-point keypoint_triplets_t is 96 KiB; the kernel charges each
 * datagram its buffer's true size, so count 128 KiB a message. */
constexpr long kBytesPerQueuedMessage = 128L << 10;
constexpr long kMinReceiveBuffer = 8L << 20;
constexpr long kMaxReceiveBuffer = 512L << 20;
/* LCM's udpm default port (lcm_udpm.c). */
constexpr int kLcmDefaultPort = 7667;

bool starts_with(const std::string &s, const char *prefix)
{
    return s.compare(0, std::strlen(prefix), prefix) == 0;
}

std::string mib(long bytes)
{
    char buf[64];
    if (bytes % (1L << 20) == 0)
        std::snprintf(buf, sizeof buf, "%ld MiB", bytes >> 20);
    else
        std::snprintf(buf, sizeof buf, "%ld bytes", bytes);
    return buf;
}

} // namespace

bool url_param(const std::string &url, const std::string &key, std::string *value)
{
    size_t q = url.find('?');
    while (q != std::string::npos) {
        size_t start = q + 1, end = url.find('&', start);
        std::string kv =
            url.substr(start, end == std::string::npos ? std::string::npos : end - start);
        if (kv.compare(0, key.size() + 1, key + "=") == 0) {
            *value = kv.substr(key.size() + 1);
            return true;
        }
        q = end;
    }
    return false;
}

int receive_buffer_for_queue(size_t queue_capacity)
{
    const long want = (long)std::min<size_t>(queue_capacity, (size_t)(kMaxReceiveBuffer >> 10)) *
                      kBytesPerQueuedMessage;
    return (int)std::min(kMaxReceiveBuffer, std::max(kMinReceiveBuffer, want));
}

std::string with_receive_buffer(const std::string &url, int bytes, bool *added)
{
    std::string v;
    *added = false;
    if (!starts_with(url, "udpm://") || url_param(url, "recv_buf_size", &v))
        return url;
    *added = true;
    return url + (url.find('?') == std::string::npos ? "?" : "&") +
           "recv_buf_size=" + std::to_string(bytes);
}

bool udpm_port(const std::string &url, int *port)
{
    if (!starts_with(url, "udpm://"))
        return false;
    std::string hostport = url.substr(std::strlen("udpm://"));
    hostport = hostport.substr(0, hostport.find('?'));
    const size_t colon = hostport.rfind(':');
    *port = kLcmDefaultPort;
    if (colon != std::string::npos)
        *port = std::atoi(hostport.c_str() + colon + 1);
    return true;
}

long kernel_rmem_max()
{
    FILE *f = std::fopen("/proc/sys/net/core/rmem_max", "r");
    long v = -1;
    if (f) {
        if (std::fscanf(f, "%ld", &v) != 1)
            v = -1;
        std::fclose(f);
    }
    return v;
}

bool ReceiveSocket::find(int port)
{
    *this = ReceiveSocket();
    DIR *d = opendir("/proc/self/fd");
    if (d == nullptr)
        return false;
    while (struct dirent *e = readdir(d)) {
        char *end;
        const long fd = std::strtol(e->d_name, &end, 10);
        if (*end != '\0' || end == e->d_name)
            continue;
        int type = 0;
        socklen_t len = sizeof type;
        if (getsockopt((int)fd, SOL_SOCKET, SO_TYPE, &type, &len) != 0 || type != SOCK_DGRAM)
            continue;
        struct sockaddr_in addr;
        len = sizeof addr;
        if (getsockname((int)fd, (struct sockaddr *)&addr, &len) != 0 ||
            addr.sin_family != AF_INET || ntohs(addr.sin_port) != port)
            continue;
        char link[64] = {0};
        const std::string path = "/proc/self/fd/" + std::string(e->d_name);
        if (readlink(path.c_str(), link, sizeof link - 1) <= 0 ||
            std::sscanf(link, "socket:[%lu]", &inode_) != 1)
            continue;
        fd_ = (int)fd;
        port_ = port;
        len = sizeof granted_;
        getsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &granted_, &len);
        break;
    }
    closedir(d);
    return found();
}

bool ReceiveSocket::force(int asked_bytes)
{
    if (!found() || asked_bytes <= 0 || (long)granted_ / 2 >= (long)asked_bytes)
        return found();
    if (setsockopt(fd_, SOL_SOCKET, SO_RCVBUFFORCE, &asked_bytes, sizeof asked_bytes) != 0) {
        force_error_ = errno;
        return false;
    }
    capped_ = granted_;
    socklen_t len = sizeof granted_;
    getsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &granted_, &len);
    return (long)granted_ / 2 >= (long)asked_bytes;
}

bool ReceiveSocket::counters(SocketCounters *out) const
{
    if (!found())
        return false;
    FILE *f = std::fopen("/proc/net/udp", "r");
    if (f == nullptr)
        return false;
    char line[512];
    bool got = false;
    /*   sl  local_address rem_address   st tx_queue:rx_queue tr:tm->when
     *   retrnsmt uid timeout inode ref pointer drops */
    while (!got && std::fgets(line, sizeof line, f)) {
        unsigned long tx = 0, rx = 0, inode = 0, drops = 0;
        if (std::sscanf(line, " %*d: %*x:%*x %*x:%*x %*x %lx:%lx %*x:%*x %*x %*u %*u %lu %*d %*x %lu",
                        &tx, &rx, &inode, &drops) == 4 &&
            inode == inode_) {
            out->rx_queue_bytes = (int64_t)rx;
            out->drops = (int64_t)drops;
            got = true;
        }
    }
    std::fclose(f);
    return got;
}

std::string ReceiveSocket::describe(int asked_bytes) const
{
    if (!found())
        return "receive socket: not found (no udpm:// socket on port " + std::to_string(port_) +
               "): kernel drops are not counted";
    std::string s = "receive buffer: asked " + mib(asked_bytes) + ", granted " +
                    mib(granted_ / 2) + " (SO_RCVBUF " + std::to_string(granted_) +
                    ", half of it the kernel's bookkeeping)";
    const long cap = kernel_rmem_max();
    const std::string cap_s = "net.core.rmem_max = " + (cap >= 0 ? std::to_string(cap) : "?");
    if (capped_ != 0)
        s += "; past the kernel's cap (" + cap_s + ", which granted " + mib(capped_ / 2) +
             ") with CAP_NET_ADMIN (SO_RCVBUFFORCE)";
    if ((long)granted_ / 2 < (long)asked_bytes) {
        s += "; the kernel capped it at " + cap_s + ": `sysctl -w net.core.rmem_max=" +
             std::to_string(asked_bytes) +
             "` raises the cap (for the next start), or give optrid CAP_NET_ADMIN";
        if (force_error_ != 0)
            s += std::string(" (SO_RCVBUFFORCE: ") + std::strerror(force_error_) + ")";
        s += "; until then what the kernel drops is counted in the status (kernel_drops)";
    }
    return s;
}

} // namespace optrid
