/*
 * priority.hpp -- the receiving threads before the workers.
 *
 * Where the kernel caps the socket buffer (a stock Debian allows 208 KiB,
 * about three 2000-point messages with their answers), the socket must be read faster than it
 * fills, and the threads that read it must not wait for a core while the
 * workers use them all.  Two threads read: LCM's own reader (udpm), which
 * moves datagrams from the socket to LCM's queue, and optrid's receiving
 * thread, which empties that queue.  Both do little work a message, so
 * running them first costs the workers almost nothing.
 *
 *   - raise_receiving_thread(), on the receiving thread before LCM starts
 *     its reader and before the workers start (both inherit it): nice
 *     kRaise below the process's, when the process may (root or
 *     CAP_SYS_NICE);
 *   - ReaderCreation, around the call that makes LCM start its reader
 *     (udpm creates it in the first lcm_subscribe, and it takes its
 *     creator's scheduling): the receiving thread runs SCHED_FIFO at the
 *     lowest real-time priority meanwhile, where permitted, and returns to
 *     its raised nice after.  A raised nice is not enough for the reader:
 *     a rig's cameras publish at the same instant, a burst larger than a
 *     stock socket buffer arrives within a millisecond, and the fair
 *     scheduler may let the task on the core finish its slice (a few ms)
 *     before a woken reader runs.  A real-time reader preempts at once; it
 *     only copies datagrams, and the kernel's real-time throttling still
 *     leaves 5 % of every second to the rest;
 *   - lower_worker_thread(), first thing on each worker: back to the
 *     process's nice and SCHED_BATCH (fair share of the CPU, but never
 *     preempting a receiving thread on wake-up), and when the receiving
 *     threads could not be raised, kLower above the process's nice instead.
 */
#ifndef OPTRID_PRIORITY_HPP
#define OPTRID_PRIORITY_HPP

#include <string>
#include <vector>

namespace optrid
{

struct ThreadPriorities {
    int process_nice = 0;        /* the nice the process started with */
    bool receivers_raised = false;
    int receiver_nice = 0;       /* the receiving threads' nice */
    int worker_nice = 0;         /* the workers' nice */
    std::string description;     /* one line for the start-up message */
};

/* Raise the calling (receiving) thread where permitted; what was done. */
ThreadPriorities raise_receiving_thread();

/* While alive, threads the calling thread creates are SCHED_FIFO (where
 * permitted); the calling thread itself returns to SCHED_OTHER at the nice
 * it had when the object is destroyed.  describe() says what the threads
 * created meanwhile got, read back from the kernel. */
class ReaderCreation
{
  public:
    ReaderCreation();
    ~ReaderCreation();
    ReaderCreation(const ReaderCreation &) = delete;
    ReaderCreation &operator=(const ReaderCreation &) = delete;

    /* Call after the reader was created (before destruction). */
    std::string describe() const;

  private:
    int nice_ = 0;
    bool realtime_ = false;
    int error_ = 0;
    std::vector<long> threads_before_;
};

/* Put the calling worker thread at the workers' priority. */
void lower_worker_thread(const ThreadPriorities &p);

} // namespace optrid

#endif
