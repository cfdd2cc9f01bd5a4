/*
 * priority.cpp -- per-thread nice values and SCHED_BATCH (Linux: the nice
 * value belongs to a thread, and a new thread inherits its creator's).
 */
#include "priority.hpp"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>

#include <dirent.h>

#include <sched.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

namespace optrid
{

namespace
{

/* The receiving threads' head start.  Nice 10 apart is a weight ratio of
 * about 10:1 in the kernel's fair scheduler: a receiving thread that wakes
 * runs at once, and a busy machine's other processes at the default nice
 * still cannot keep it off a core for long. */
constexpr int kRaise = 10;
/* Without the right to raise: the workers step back instead (nice 3 is a
 * weight ratio of about 2:1 against the receiving threads, and leaves the
 * workers most of their share against other processes). */
constexpr int kLower = 3;

long thread_id()
{
    return (long)syscall(SYS_gettid);
}

int nice_of_thread()
{
    errno = 0;
    int v = getpriority(PRIO_PROCESS, (id_t)thread_id());
    return errno == 0 ? v : 0;
}

bool set_nice_of_thread(int nice)
{
    return setpriority(PRIO_PROCESS, (id_t)thread_id(), nice) == 0;
}

/* The process's thread ids (Linux: /proc/self/task). */
std::vector<long> thread_ids()
{
    std::vector<long> ids;
    DIR *d = opendir("/proc/self/task");
    if (d == nullptr)
        return ids;
    while (struct dirent *e = readdir(d)) {
        char *end = nullptr;
        long id = std::strtol(e->d_name, &end, 10);
        if (end != e->d_name && *end == '\0')
            ids.push_back(id);
    }
    closedir(d);
    std::sort(ids.begin(), ids.end());
    return ids;
}

const char *policy_name(int policy)
{
    switch (policy) {
    case SCHED_OTHER:
        return "SCHED_OTHER";
    case SCHED_BATCH:
        return "SCHED_BATCH";
    case SCHED_IDLE:
        return "SCHED_IDLE";
    case SCHED_FIFO:
        return "SCHED_FIFO";
    case SCHED_RR:
        return "SCHED_RR";
    default:
        return "an unknown policy";
    }
}

} // namespace

ReaderCreation::ReaderCreation() : nice_(nice_of_thread()), threads_before_(thread_ids())
{
    struct sched_param sp;
    std::memset(&sp, 0, sizeof sp);
    sp.sched_priority = sched_get_priority_min(SCHED_FIFO);
    realtime_ = sched_setscheduler(0, SCHED_FIFO, &sp) == 0;
    error_ = realtime_ ? 0 : errno;
}

ReaderCreation::~ReaderCreation()
{
    if (!realtime_)
        return;
    struct sched_param sp;
    std::memset(&sp, 0, sizeof sp);
    /* Leaving a real-time policy is always permitted; the nice survives
     * the round trip but is set again in case. */
    (void)sched_setscheduler(0, SCHED_OTHER, &sp);
    (void)set_nice_of_thread(nice_);
}

std::string ReaderCreation::describe() const
{
    std::string out;
    for (long id : thread_ids()) {
        if (std::binary_search(threads_before_.begin(), threads_before_.end(), id))
            continue;
        const int policy = sched_getscheduler((pid_t)id);
        struct sched_param sp;
        std::memset(&sp, 0, sizeof sp);
        (void)sched_getparam((pid_t)id, &sp);
        out += std::string(out.empty() ? "" : "; ") + "LCM's reader (thread " +
               std::to_string(id) + ") at " + policy_name(policy);
        if (policy == SCHED_FIFO || policy == SCHED_RR)
            out += " priority " + std::to_string(sp.sched_priority);
        else {
            errno = 0;
            const int nice = getpriority(PRIO_PROCESS, (id_t)id);
            out += " nice " + std::to_string(errno == 0 ? nice : 0);
        }
    }
    if (out.empty())
        out = "LCM started no reader thread";
    if (!realtime_)
        out += std::string(" (SCHED_FIFO needs CAP_SYS_NICE or RLIMIT_RTPRIO: ") +
               std::strerror(error_) + ")";
    return out;
}

ThreadPriorities raise_receiving_thread()
{
    ThreadPriorities p;
    p.process_nice = nice_of_thread();
    const int want = p.process_nice - kRaise < -20 ? -20 : p.process_nice - kRaise;
    p.receivers_raised = want < p.process_nice && set_nice_of_thread(want);
    if (p.receivers_raised) {
        p.receiver_nice = want;
        p.worker_nice = p.process_nice;
        p.description = "receiving threads at nice " + std::to_string(want) + ", workers at " +
                        std::to_string(p.worker_nice) + " (SCHED_BATCH)";
    } else {
        const int err = errno;
        p.receiver_nice = p.process_nice;
        p.worker_nice = p.process_nice + kLower > 19 ? 19 : p.process_nice + kLower;
        p.description = "receiving threads at nice " + std::to_string(p.receiver_nice) +
                        " (raising them needs CAP_SYS_NICE: " + std::strerror(err) +
                        "), workers at " + std::to_string(p.worker_nice) + " (SCHED_BATCH)";
    }
    return p;
}

void lower_worker_thread(const ThreadPriorities &p)
{
    struct sched_param sp;
    std::memset(&sp, 0, sizeof sp);
    /* Lowering is always permitted; a failure leaves the thread as it was,
     * which is correct if slower to give way. */
    (void)sched_setscheduler(0, SCHED_BATCH, &sp);
    (void)set_nice_of_thread(p.worker_nice);
}

} // namespace optrid
