// The pieces the realtime plant uses to share its command state between two threads of different
// priorities: the priority-inheritance mutex and the per-thread SCHED_FIFO priority.
#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <iterator>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>

#include "ntvarm/node/priority_inheritance_mutex.hpp"
#include "ntvarm/node/realtime_setup.hpp"

namespace ntvarm {
namespace {

TEST(PriorityInheritanceMutex, ExcludesOtherThreads) {
  PriorityInheritanceMutex mutex;
  {
    const std::lock_guard lock(mutex);
    bool taken_elsewhere = true;
    std::thread([&] { taken_elsewhere = mutex.try_lock(); }).join();
    EXPECT_FALSE(taken_elsewhere);
  }
  bool taken_elsewhere = false;
  std::thread([&] {
    taken_elsewhere = mutex.try_lock();
    if (taken_elsewhere) mutex.unlock();
  }).join();
  EXPECT_TRUE(taken_elsewhere);
}

// The kernel's effective priority of a thread (field 18 of /proc/self/task/TID/stat: -1 - the real-time
// priority for SCHED_FIFO), which a priority-inheritance boost raises and sched_getparam does not show.
int effective_priority(pid_t tid) {
  std::ifstream stat("/proc/self/task/" + std::to_string(tid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
  std::istringstream fields(text.substr(text.rfind(')') + 2));  // after "pid (comm) "
  std::string field;
  for (int i = 3; i <= 18 && fields >> field; ++i) {
  }
  return std::stoi(field);
}

// A SCHED_FIFO 2 thread holds the mutex; a SCHED_FIFO 5 thread blocks on it and lends the holder its
// priority until the holder lets go (a std::mutex would leave the holder at 2).
TEST(PriorityInheritanceMutex, LendsTheWaitersPriorityToTheHolder) {
  PriorityInheritanceMutex mutex;
  std::atomic<pid_t> holder_tid{0};
  std::atomic<bool> release{false}, holding{false};
  std::string refused;
  std::thread holder([&] {
    refused = set_thread_fifo_priority(2);
    holder_tid = gettid();
    const std::lock_guard lock(mutex);
    holding = true;
    while (!release) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  });
  while (!holding) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  if (!refused.empty()) {
    release = true;
    holder.join();
    GTEST_SKIP() << "no real-time privilege here: " << refused;
  }
  EXPECT_EQ(effective_priority(holder_tid), -3);
  std::thread waiter([&] {
    set_thread_fifo_priority(5);
    const std::lock_guard lock(mutex);
  });
  int boosted = 0;
  for (int i = 0; i < 1000 && boosted != -6; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
    boosted = effective_priority(holder_tid);
  }
  EXPECT_EQ(boosted, -6) << "the holder was not raised to its waiter's priority";
  release = true;
  waiter.join();
  holder.join();
}

// One thread's priority changes, and only that thread's: the caller's stays as it was.
TEST(SetThreadFifoPriority, ChangesOnlyTheGivenThread) {
  EXPECT_THROW(set_thread_fifo_priority(0), std::invalid_argument);
  EXPECT_THROW(set_thread_fifo_priority(100), std::invalid_argument);
  int caller_policy = -1;
  sched_param caller{};
  ASSERT_EQ(pthread_getschedparam(pthread_self(), &caller_policy, &caller), 0);
  std::string refused;
  int policy = -1;
  sched_param param{};
  std::thread([&] {
    refused = set_thread_fifo_priority(3);
    pthread_getschedparam(pthread_self(), &policy, &param);
  }).join();
  int after_policy = -1;
  sched_param after{};
  ASSERT_EQ(pthread_getschedparam(pthread_self(), &after_policy, &after), 0);
  EXPECT_EQ(after_policy, caller_policy);
  EXPECT_EQ(after.sched_priority, caller.sched_priority);
  if (!refused.empty()) {
    EXPECT_NE(refused.find("SCHED_FIFO 3"), std::string::npos) << refused;
    EXPECT_NE(policy, SCHED_FIFO);
    GTEST_SKIP() << "no real-time privilege here: " << refused;
  }
  EXPECT_EQ(policy, SCHED_FIFO);
  EXPECT_EQ(param.sched_priority, 3);
}

// Another thread's priority, as the plant's receive thread raises its stepping thread's.
TEST(SetThreadFifoPriority, ChangesAnotherThread) {
  std::mutex m;
  std::unique_lock hold(m);
  std::thread other([&] { const std::lock_guard wait(m); });
  const std::string refused = set_thread_fifo_priority(other.native_handle(), 4);
  int policy = -1;
  sched_param param{};
  pthread_getschedparam(other.native_handle(), &policy, &param);
  hold.unlock();
  other.join();
  if (!refused.empty()) GTEST_SKIP() << "no real-time privilege here: " << refused;
  EXPECT_EQ(policy, SCHED_FIFO);
  EXPECT_EQ(param.sched_priority, 4);
}

}  // namespace
}  // namespace ntvarm
