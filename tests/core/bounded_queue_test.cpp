// core::BoundedQueue: order, the bound, resuming at half, close() draining, abort() releasing a
// waiting producer.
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
