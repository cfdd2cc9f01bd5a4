/*
 * receive_socket.hpp -- the kernel's side of a udpm:// input: the socket
 * buffer optrid asks for, what the kernel grants, and what it drops.
 *
 * LCM's udpm provider reads its socket on a thread of its own, into a queue
 * that lcm_handle() empties.  Datagrams that arrive while the socket's
 * buffer is full are dropped by the kernel, before any program sees them:
 * no sequence number can show the ones after a publisher's last message.
 * The kernel counts them per socket (the `drops` column of /proc/net/udp),
 * and this is where optrid reads that count.
 *
 *   - A udpm:// URL without recv_buf_size gets one sized for optrid's
 *     queue (receive_buffer_for_queue()); LCM's default is the kernel's
 *     (net.core.rmem_default: 208 KiB on a stock Debian, three 2000-point
 *     messages).
 *   - The kernel caps the buffer at net.core.rmem_max.  A process with
 *     CAP_NET_ADMIN may go past the cap (SO_RCVBUFFORCE), and force() does;
 *     otherwise describe() says what the cap cut and names the sysctl that
 *     raises it.
 *   - LCM does not expose its socket: it is found among the process's file
 *     descriptors as the UDP socket bound to the URL's port.
 */
#ifndef OPTRID_RECEIVE_SOCKET_HPP
#define OPTRID_RECEIVE_SOCKET_HPP

#include <cstdint>
#include <string>

namespace optrid
{

/* LCM 1.3.1's default URL (lcm.c), used when neither --lcm-url nor
 * $LCM_DEFAULT_URL gives one. */
extern const char *const kLcmDefaultUrl;

/* The value of `key` in a URL's query ("udpm://a:7667?ttl=0&recv_buf_size=1"). */
bool url_param(const std::string &url, const std::string &key, std::string *value);

/* The receive buffer optrid asks for: room for `queue_capacity` messages
 * of about 2000 three-view points (96 KiB each, 128 KiB with the kernel's
 * bookkeeping), at least 8 MiB, at most 512 MiB. */
int receive_buffer_for_queue(size_t queue_capacity);

/* A udpm:// URL without recv_buf_size, with recv_buf_size=bytes added;
 * any other URL unchanged.  *added tells which. */
std::string with_receive_buffer(const std::string &url, int bytes, bool *added);

/* The UDP port of a udpm:// URL (LCM's default 7667 when it names none);
 * false for another provider. */
bool udpm_port(const std::string &url, int *port);

/* The cap the kernel puts on SO_RCVBUF (net.core.rmem_max), or -1. */
long kernel_rmem_max();

/* The kernel's counters of one UDP socket, from /proc/net/udp. */
struct SocketCounters {
    int64_t rx_queue_bytes = 0; /* waiting to be read */
    int64_t drops = 0;          /* dropped since the socket was made */
};

class ReceiveSocket
{
  public:
    /* Find the process's UDP socket bound to `port` (LCM's receive socket;
     * call it once LCM has subscribed).  false when there is none. */
    bool find(int port);
    bool found() const { return inode_ != 0; }

    /* SO_RCVBUF as the kernel reports it: twice what it accepted of the
     * request, the second half being its bookkeeping of each datagram. */
    int granted_bytes() const { return granted_; }

    /* When the kernel granted less than `asked_bytes` (its cap,
     * net.core.rmem_max), ask again past the cap with SO_RCVBUFFORCE,
     * which a process with CAP_NET_ADMIN may.  true when the buffer now
     * holds asked_bytes; describe() says what happened either way. */
    bool force(int asked_bytes);

    /* Read the socket's line of /proc/net/udp; false when it is gone. */
    bool counters(SocketCounters *out) const;

    /* One line for the start-up message: asked, granted, and the cap with
     * the sysctl that raises it when the cap cut the request.  asked_bytes
     * 0: the URL left the size to the kernel. */
    std::string describe(int asked_bytes) const;

  private:
    unsigned long inode_ = 0;
    int fd_ = -1;
    int port_ = 0;
    int granted_ = 0;
    int capped_ = 0;      /* SO_RCVBUF before force() raised it, or 0 */
    int force_error_ = 0; /* errno of SO_RCVBUFFORCE, or 0 */
};

} // namespace optrid

#endif
