// A mutex with priority inheritance, for state shared by threads of different real-time priorities: while a
// low-priority thread holds it, a higher one waiting for it lends that thread its priority, so threads of
// the priorities in between cannot keep it from releasing the lock (std::mutex does not do this).
#pragma once

#include <pthread.h>

namespace ntvarm {

class PriorityInheritanceMutex {
 public:
  PriorityInheritanceMutex();
  ~PriorityInheritanceMutex();
  PriorityInheritanceMutex(const PriorityInheritanceMutex&) = delete;
  PriorityInheritanceMutex& operator=(const PriorityInheritanceMutex&) = delete;

  // Lockable, for std::lock_guard and std::unique_lock.
  void lock();
  void unlock();
  bool try_lock();

 private:
  pthread_mutex_t mutex_;
};

}  // namespace ntvarm
