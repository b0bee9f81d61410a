// What a periodic control loop asks of the operating system: a real-time scheduling class, so that neither
// compile jobs nor other processes delay a period, memory locked against paging, and no timer slack on its
// sleeps. Each request may be refused (no privilege, a container without CAP_SYS_NICE); the node then runs
// without it and reports what it got.
#pragma once

#include <pthread.h>

#include <string>

namespace ntvarm {

struct RealtimeGrant {
  int fifo_priority = 0;       // SCHED_FIFO priority obtained, 0: the default (time-shared) class
  bool memory_locked = false;  // mlockall(MCL_CURRENT | MCL_FUTURE) succeeded
  int cpu = -1;                // the CPU the threads are bound to, -1: any
  std::string refused;         // what was asked for and refused, and why (empty if nothing)
};

/// Applies to the calling thread and to every thread it creates afterwards (they inherit policy and
/// affinity), so call it before the DDS participant starts its receive threads. fifo_priority in 1..99 asks
/// for SCHED_FIFO (0: leave the scheduling class alone); cpu >= 0 binds the threads to that CPU (a loop whose
/// processes share one CPU hands over without waking another, which on a virtual machine costs tens of us);
/// the timer slack of the thread is set to 1 ns either way; lock_memory also makes malloc keep the memory it
/// gets (no trimming of the heap, no separate mappings for large blocks). Throws std::invalid_argument for a
/// priority outside 0..99.
RealtimeGrant enter_realtime(int fifo_priority, bool lock_memory, int cpu = -1);

/// Moves one thread alone (not the threads it made before) to SCHED_FIFO `fifo_priority` (1..99, else
/// std::invalid_argument): the calling thread, or `thread`. Returns the reason it was refused, empty on
/// success.
std::string set_thread_fifo_priority(int fifo_priority);
std::string set_thread_fifo_priority(pthread_t thread, int fifo_priority);

}  // namespace ntvarm
