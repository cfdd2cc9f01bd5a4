/*
 * workers.hpp -- the bounded queue between the receiving thread and the
 * worker threads, and the workers.
 *
 * The receiving thread only copies a good message into the queue (or, when
 * the queue is full, has it answered MESSAGE_OVERLOADED), so the socket is
 * drained at once whatever the triangulation costs.  Workers split each
 * message into chunks and take chunks of the oldest message first: an idle
 * daemon answers a message with all its threads (latency of one batch call
 * on N threads), a busy one keeps every thread on its own chunk
 * (throughput).  The worker that completes a message's last chunk encodes
 * and hands over the answer.
 *
 * Memory is fixed: at most `capacity` queued messages and threads + 1
 * messages in work, with buffers reused across messages.
 */
#ifndef OPTRID_WORKERS_HPP
#define OPTRID_WORKERS_HPP

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "handler.hpp"

namespace optrid
{

/* A received message waiting for a worker. */
struct Item {
    std::string out_channel;
    std::vector<uint8_t> bytes;
    int64_t recv_utime = 0;
    std::shared_ptr<const Calibration> calibration;
};

/* Where answers go (the loop's publisher; a test's collector). */
class AnswerSink
{
  public:
    virtual ~AnswerSink() = default;
    /* The next out_seq: one per answer, from any thread. */
    virtual int64_t next_out_seq() = 0;
    /* Publish one answer (any thread). */
    virtual void deliver(const std::string &channel, const std::vector<uint8_t> &answer,
                         const Outcome &outcome) = 0;
};

class WorkerPool
{
  public:
    /* Starts `threads` workers (>= 1); each runs on_start first (the
     * daemon lowers the workers' priority there, priority.hpp). */
    WorkerPool(const Handler &handler, AnswerSink *sink, int threads, size_t capacity,
               std::function<void()> on_start = {});
    ~WorkerPool();

    /* An empty item, with a buffer from earlier messages when there is one. */
    std::unique_ptr<Item> acquire();
    /* Give an item back unused (its buffer is kept for the next one). */
    void release(std::unique_ptr<Item> item);
    /* Queue an item; false when the queue is full (the caller answers it;
     * the item stays with the caller). */
    bool try_push(std::unique_ptr<Item> &item);
    /* Queue an item, waiting for room (offline input, where waiting loses
     * nothing). */
    void push_wait(std::unique_ptr<Item> item);

    size_t depth() const;
    size_t capacity() const { return capacity_; }
    int threads() const { return (int)threads_.size(); }

    /* Every queued message answered, nothing in work. */
    bool idle() const;
    /* Wait up to timeout_ms for idle(); returns idle(). */
    bool wait_idle(int timeout_ms);
    /* Answer the queued messages that have not started MESSAGE_OVERLOADED
     * (a second stop request: exit soon, still one answer per message). */
    void abandon_queued(const std::string &why);
    /* Finish what is queued and in work, then join the workers. */
    void shutdown();

  private:
    /* A message in work. */
    struct Slot {
        Job job;
        std::unique_ptr<Item> item;
        size_t next_lo = 0; /* first point no worker has taken yet */
        size_t chunk = 0;   /* points per chunk */
        size_t pending = 0; /* chunks not finished */
    };

    /* idle(), with mutex_ held: nothing queued, no chunk left to take, no
     * worker holding a message or chunk. */
    bool nothing_left() const { return queue_.empty() && open_.empty() && busy_ == 0; }
    void run();
    void start_message(std::unique_lock<std::mutex> &lock);
    void finish_slot(Slot *slot);
    void answer_overloaded(std::unique_ptr<Item> item, const std::string &why);

    const Handler &handler_;
    AnswerSink *sink_;
    const size_t capacity_;

    mutable std::mutex mutex_;
    std::condition_variable work_cv_, room_cv_, idle_cv_;
    std::deque<std::unique_ptr<Item>> queue_;
    std::vector<std::unique_ptr<Item>> spare_items_;
    std::vector<std::unique_ptr<Slot>> slots_;
    std::vector<Slot *> free_slots_;
    std::deque<Slot *> open_; /* messages with chunks not yet taken, oldest first */
    int busy_ = 0;            /* workers holding a message or chunk */
    bool abandon_ = false;
    std::string abandon_why_;
    bool stopping_ = false;
    std::vector<std::thread> threads_;
};

} // namespace optrid

#endif
