#pragma once
// A bounded single-producer, single-consumer queue of blocks between two threads: push() waits
// while `cap` blocks are queued, so memory stays bounded when the consumer falls behind. A
// producer that found the queue full resumes once the consumer has taken it down to half: one
// wake-up per half queue instead of one per block (a wake-up is a system call and an
// inter-processor interrupt). Likewise a consumer
// that found it empty resumes once `wake_at` blocks are queued (1 unless given), or at close()
// or abort(): for a consumer faster than its producer, one wake-up per `wake_at` blocks.
// close() ends the stream from the producer's side (pop() drains what is queued, then returns
// false); abort() ends it from the consumer's side (push() then drops the block and returns
// false, so the producer can stop).
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <mutex>
#include <utility>

namespace asvnav::core {

template <class T> class BoundedQueue {
public:
  explicit BoundedQueue(std::size_t cap, std::size_t wake_at = 1)
      : cap_(cap < 1 ? 1 : cap), resume_(cap_ / 2),
        wake_at_(wake_at < 1 ? 1 : (wake_at > cap_ ? cap_ : wake_at)) {}

  /// Like push() but never waits: false (the block dropped) when full or aborted.
  bool try_push(T&& b) {
    std::lock_guard l(m_);
    return enqueue(std::move(b));
  }
  /// False when the consumer has aborted; the block is then dropped.
  bool push(T&& b) {
    std::unique_lock l(m_);
    if (q_.size() >= cap_)
      not_full_.wait(l, [&] { return q_.size() <= resume_ || aborted_; });
    return enqueue(std::move(b));
  }
  /// False once the producer has closed the queue and it is empty, or after abort().
  bool pop(T& b) {
    std::unique_lock l(m_);
    if (q_.empty())
      not_empty_.wait(l, [&] { return q_.size() >= wake_at_ || closed_ || aborted_; });
    return dequeue(b);
  }
  /// Like pop() but never waits: false when nothing is queued (or after abort()).
  bool try_pop(T& b) {
    std::lock_guard l(m_);
    return dequeue(b);
  }
  void close() {
    std::lock_guard l(m_);
    closed_ = true;
    not_empty_.notify_all();
  }
  void abort() {
    std::lock_guard l(m_);
    aborted_ = true;
    not_full_.notify_all();
    not_empty_.notify_all();
  }

private:
  // With the lock held.
  bool enqueue(T&& b) {
    if (aborted_ || q_.size() >= cap_)
      return false;
    q_.push_back(std::move(b));
    if (q_.size() == wake_at_) // a waiting consumer waits for exactly this size (or the end)
      not_empty_.notify_one();
    return true;
  }
  bool dequeue(T& b) {
    if (q_.empty() || aborted_)
      return false;
    b = std::move(q_.front());
    q_.pop_front();
    if (q_.size() == resume_) // a waiting producer waits for exactly this size (or abort)
      not_full_.notify_one();
    return true;
  }

  std::size_t cap_;
  std::size_t resume_;  ///< a producer waiting on a full queue resumes at this size
  std::size_t wake_at_; ///< a consumer waiting on an empty queue resumes at this size
  std::mutex m_;
  std::condition_variable not_full_, not_empty_;
  std::deque<T> q_;
  bool closed_ = false, aborted_ = false;
};

} // namespace asvnav::core
