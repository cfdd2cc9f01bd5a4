/*
 * workers.cpp -- queue, chunk scheduling, answers.
 */
#include "workers.hpp"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>

#include <pthread.h>

#include "optri_points3d_t.h"

namespace optrid
{

namespace
{

/* Chunks of at least this many points: below it the per-chunk overhead
 * (a lock, a batch call) starts to show. */
constexpr size_t kMinChunk = 256;

} // namespace

WorkerPool::WorkerPool(const Handler &handler, AnswerSink *sink, int threads, size_t capacity,
                       std::function<void()> on_start)
    : handler_(handler), sink_(sink), capacity_(capacity ? capacity : 1)
{
    if (threads < 1)
        threads = 1;
    for (int i = 0; i < threads + 1; ++i) {
        slots_.push_back(std::make_unique<Slot>());
        free_slots_.push_back(slots_.back().get());
    }
    /* Workers never take signals: the receiving thread (which started us)
     * does, through its self-pipe. */
    sigset_t all, old;
    sigfillset(&all);
    pthread_sigmask(SIG_BLOCK, &all, &old);
    for (int i = 0; i < threads; ++i)
        threads_.emplace_back([this, on_start] {
            if (on_start)
                on_start();
            run();
        });
    pthread_sigmask(SIG_SETMASK, &old, nullptr);
}

WorkerPool::~WorkerPool()
{
    shutdown();
}

std::unique_ptr<Item> WorkerPool::acquire()
{
    {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!spare_items_.empty()) {
            std::unique_ptr<Item> item = std::move(spare_items_.back());
            spare_items_.pop_back();
            return item;
        }
    }
    return std::make_unique<Item>();
}

void WorkerPool::release(std::unique_ptr<Item> item)
{
    item->calibration.reset(); /* old calibrations go as soon as unused */
    item->out_channel.clear();
    std::lock_guard<std::mutex> lock(mutex_);
    if (spare_items_.size() < capacity_ + threads_.size() + 2)
        spare_items_.push_back(std::move(item));
}

bool WorkerPool::try_push(std::unique_ptr<Item> &item)
{
    std::lock_guard<std::mutex> lock(mutex_);
    if (queue_.size() >= capacity_)
        return false;
    queue_.push_back(std::move(item));
    work_cv_.notify_one();
    return true;
}

void WorkerPool::push_wait(std::unique_ptr<Item> item)
{
    std::unique_lock<std::mutex> lock(mutex_);
    room_cv_.wait(lock, [this] { return queue_.size() < capacity_ || abandon_; });
    queue_.push_back(std::move(item));
    work_cv_.notify_one();
}

size_t WorkerPool::depth() const
{
    std::lock_guard<std::mutex> lock(mutex_);
    return queue_.size();
}

bool WorkerPool::idle() const
{
    std::lock_guard<std::mutex> lock(mutex_);
    return nothing_left();
}

bool WorkerPool::wait_idle(int timeout_ms)
{
    std::unique_lock<std::mutex> lock(mutex_);
    return idle_cv_.wait_for(lock, std::chrono::milliseconds(timeout_ms),
                             [this] { return nothing_left(); });
}

void WorkerPool::abandon_queued(const std::string &why)
{
    std::lock_guard<std::mutex> lock(mutex_);
    abandon_ = true;
    abandon_why_ = why;
    work_cv_.notify_all();
    room_cv_.notify_all();
}

void WorkerPool::shutdown()
{
    {
        std::lock_guard<std::mutex> lock(mutex_);
        stopping_ = true;
        work_cv_.notify_all();
    }
    for (std::thread &t : threads_)
        if (t.joinable())
            t.join();
}

void WorkerPool::answer_overloaded(std::unique_ptr<Item> item, const std::string &why)
{
    Request req{item->bytes.data(), item->bytes.size(), item->recv_utime, item->calibration};
    Check c;
    std::vector<uint8_t> answer;
    Outcome o;
    handler_.check(req, &c);
    handler_.answer_without_points(c, OPTRI_POINTS3D_T_MESSAGE_OVERLOADED, why,
                                   sink_->next_out_seq(), item->recv_utime, now_utime(), &answer,
                                   &o);
    sink_->deliver(item->out_channel, answer, o);
    release(std::move(item));
}

void WorkerPool::finish_slot(Slot *slot)
{
    thread_local std::vector<uint8_t> answer;
    Outcome o;
    const int64_t out_seq = sink_->next_out_seq();
    try {
        handler_.finish(&slot->job, out_seq, now_utime(), &answer, &o);
    } catch (const std::exception &e) {
        /* Encoding the points failed (memory): still one answer. */
        handler_.answer_without_points(slot->job.check, OPTRI_POINTS3D_T_MESSAGE_INTERNAL_ERROR,
                                       std::string("while encoding the answer: ") + e.what(),
                                       out_seq, slot->job.recv_utime, now_utime(), &answer, &o);
    }
    sink_->deliver(slot->item->out_channel, answer, o);
    release(std::move(slot->item));
    slot->job.core.reset();
    slot->job.check = Check();
    std::lock_guard<std::mutex> lock(mutex_);
    free_slots_.push_back(slot);
    work_cv_.notify_all();
}

/* Called with the lock held, a queued item and a free slot available;
 * returns with the lock held. */
void WorkerPool::start_message(std::unique_lock<std::mutex> &lock)
{
    std::unique_ptr<Item> item = std::move(queue_.front());
    queue_.pop_front();
    Slot *slot = free_slots_.back();
    free_slots_.pop_back();
    busy_++;
    room_cv_.notify_one();
    lock.unlock();

    Request req{item->bytes.data(), item->bytes.size(), item->recv_utime, item->calibration};
    Check c;
    handler_.check(req, &c);
    if (c.message_status != OPTRI_POINTS3D_T_MESSAGE_OK) {
        /* The receiving thread checked it already with the same snapshot,
         * so this does not happen; answer it all the same. */
        std::vector<uint8_t> answer;
        Outcome o;
        handler_.answer_without_points(c, 0, std::string(), sink_->next_out_seq(), item->recv_utime,
                                       now_utime(), &answer, &o);
        sink_->deliver(item->out_channel, answer, o);
        release(std::move(item));
        lock.lock();
        free_slots_.push_back(slot);
        busy_--;
        work_cv_.notify_all();
        return;
    }
    const bool begun = handler_.begin(&slot->job, req, c);
    slot->item = std::move(item);
    if (!begun || slot->job.n == 0) {
        finish_slot(slot);
        lock.lock();
        busy_--;
        work_cv_.notify_all();
        return;
    }
    const size_t n = slot->job.n,
                 per_thread = (n + 2 * threads_.size() - 1) / (2 * threads_.size());
    slot->chunk = std::max(kMinChunk, per_thread);
    slot->next_lo = 0;
    slot->pending = (n + slot->chunk - 1) / slot->chunk;
    lock.lock();
    open_.push_back(slot);
    busy_--;
    work_cv_.notify_all();
}

void WorkerPool::run()
{
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
        if (!open_.empty()) {
            Slot *s = open_.front();
            const size_t lo = s->next_lo, hi = std::min(s->job.n, lo + s->chunk);
            s->next_lo = hi;
            if (hi == s->job.n)
                open_.pop_front();
            busy_++;
            lock.unlock();
            handler_.work(&s->job, lo, hi);
            lock.lock();
            if (--s->pending == 0) {
                lock.unlock();
                finish_slot(s);
                lock.lock();
            }
            busy_--;
        } else if (!queue_.empty() && abandon_) {
            std::unique_ptr<Item> item = std::move(queue_.front());
            queue_.pop_front();
            busy_++;
            room_cv_.notify_one();
            const std::string why = abandon_why_;
            lock.unlock();
            answer_overloaded(std::move(item), why);
            lock.lock();
            busy_--;
        } else if (!queue_.empty() && !free_slots_.empty()) {
            start_message(lock);
        } else {
            if (nothing_left()) {
                idle_cv_.notify_all();
                if (stopping_)
                    break;
            }
            work_cv_.wait(lock);
            continue;
        }
        if (nothing_left()) {
            idle_cv_.notify_all();
            work_cv_.notify_all(); /* let stopping workers see it */
        }
    }
}

} // namespace optrid
