// core::BoundedQueue: order, the bound, resuming at half, a consumer resuming at its wake-up
// size, close() draining, abort() releasing a waiting producer.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

#include "asvnav/core/bounded_queue.h"

namespace asvnav::core {
namespace {

TEST(BoundedQueue, DeliversInOrderAndDrainsAfterClose) {
  BoundedQueue<int> q(4);
  std::vector<int> got;
  std::thread consumer([&] {
    int v = 0;
    while (q.pop(v))
      got.push_back(v);
  });
  for (int i = 0; i < 1000; ++i)
    ASSERT_TRUE(q.push(int{i}));
  q.close();
  consumer.join();
  ASSERT_EQ(got.size(), 1000u);
  for (int i = 0; i < 1000; ++i)
    EXPECT_EQ(got[static_cast<std::size_t>(i)], i);
}

TEST(BoundedQueue, HoldsAtMostItsCapacity) {
  BoundedQueue<int> q(2);
  EXPECT_TRUE(q.try_push(1));
  EXPECT_TRUE(q.try_push(2));
  EXPECT_FALSE(q.try_push(3)); // full: dropped, not waited for
  int v = 0;
  EXPECT_TRUE(q.try_pop(v));
  EXPECT_EQ(v, 1);
  EXPECT_TRUE(q.try_pop(v));
  EXPECT_EQ(v, 2);
  EXPECT_FALSE(q.try_pop(v)); // empty
  // A blocking push waits while full, until the consumer takes one.
  EXPECT_TRUE(q.push(4));
  EXPECT_TRUE(q.push(5));
  std::atomic<bool> pushed{false};
  std::thread producer([&] {
    EXPECT_TRUE(q.push(6));
    pushed = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_FALSE(pushed.load()); // still waiting (the queue holds 2)
  EXPECT_TRUE(q.pop(v));
  producer.join();
  EXPECT_TRUE(pushed.load());
  EXPECT_EQ(v, 4);
}

// A producer that found the queue full sleeps until it is down to half (one wake-up per half
// queue), and then gets its block in after the others.
TEST(BoundedQueue, AWaitingProducerResumesAtHalf) {
  BoundedQueue<int> q(4);
  for (int i = 0; i < 4; ++i)
    ASSERT_TRUE(q.push(int{i}));
  std::atomic<bool> pushed{false};
  std::thread producer([&] {
    EXPECT_TRUE(q.push(4));
    pushed = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(20)); // the producer is waiting
  EXPECT_FALSE(pushed.load());
  int v = -1;
  EXPECT_TRUE(q.pop(v)); // 3 left: not yet
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_FALSE(pushed.load());
  EXPECT_TRUE(q.pop(v)); // 2 left: half, the producer resumes
  producer.join();
  EXPECT_TRUE(pushed.load());
  std::vector<int> rest;
  while (q.try_pop(v))
    rest.push_back(v);
  EXPECT_EQ(rest, (std::vector<int>{2, 3, 4}));
}

// A consumer that found the queue empty sleeps until wake_at blocks are queued (one wake-up per
// wake_at blocks), or until close(); one that finds blocks queued takes them at once.
TEST(BoundedQueue, AWaitingConsumerResumesAtItsWakeUpSize) {
  BoundedQueue<int> q(8, 3);
  std::atomic<int> got{-1};
  std::thread consumer([&] {
    int v = -1;
    EXPECT_TRUE(q.pop(v));
    got = v;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(20)); // the consumer is waiting
  ASSERT_TRUE(q.push(10));
  ASSERT_TRUE(q.push(11));
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(got.load(), -1); // 2 queued: not yet
  ASSERT_TRUE(q.push(12));   // 3: it resumes, with the oldest
  consumer.join();
  EXPECT_EQ(got.load(), 10);
  int v = -1;
  EXPECT_TRUE(q.pop(v)); // blocks queued: no wait
  EXPECT_EQ(v, 11);
  EXPECT_TRUE(q.pop(v));
  EXPECT_EQ(v, 12);
  // close() releases a consumer waiting with fewer than wake_at queued, and it drains them.
  std::vector<int> rest;
  std::atomic<int> n_rest{0};
  std::thread drain([&] {
    int w = -1;
    while (q.pop(w)) {
      rest.push_back(w);
      ++n_rest;
    }
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(q.push(13));
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_EQ(n_rest.load(), 0); // 1 queued: still waiting
  q.close();
  drain.join();
  EXPECT_EQ(rest, (std::vector<int>{13}));
  // A wake-up size above the capacity is the capacity (else a waiting consumer would never
  // resume before close()).
  BoundedQueue<int> small(2, 5);
  std::atomic<bool> popped{false};
  std::thread c2([&] {
    int w = -1;
    EXPECT_TRUE(small.pop(w));
    popped = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_TRUE(small.push(1));
  ASSERT_TRUE(small.push(2));
  c2.join();
  EXPECT_TRUE(popped.load());
}

TEST(BoundedQueue, AbortReleasesAWaitingProducerAndDropsTheRest) {
  BoundedQueue<int> q(1);
  ASSERT_TRUE(q.push(1));
  bool result = true;
  std::thread producer([&] { result = q.push(2); }); // waits: full
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  q.abort();
  producer.join();
  EXPECT_FALSE(result);
  int v = 0;
  EXPECT_FALSE(q.pop(v)); // nothing after abort, not even what was queued
  EXPECT_FALSE(q.push(3));
  EXPECT_FALSE(q.try_push(3));
}

} // namespace
} // namespace asvnav::core
