#include "ntvarm/node/realtime_setup.hpp"

#include <malloc.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/prctl.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace ntvarm {

RealtimeGrant enter_realtime(int fifo_priority, bool lock_memory, int cpu) {
  if (fifo_priority < 0 || fifo_priority > 99) {
    throw std::invalid_argument("real-time priority must be in 0..99 (0: none), got " +
                                std::to_string(fifo_priority));
  }
  RealtimeGrant grant;
  // The default slack lets the kernel defer a timed wake-up by 50 us to batch timers: a twentieth of a
  // 1 ms period, for nothing (real-time threads have none anyway).
  prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
  if (fifo_priority > 0) {
    sched_param param{};
    param.sched_priority = fifo_priority;
    if (sched_setscheduler(0, SCHED_FIFO, &param) == 0) {
      grant.fifo_priority = fifo_priority;
    } else {
      grant.refused +=
          std::string("SCHED_FIFO ") + std::to_string(fifo_priority) + ": " + std::strerror(errno);
    }
  }
  if (cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    if (cpu < CPU_SETSIZE) CPU_SET(cpu, &set);
    if (cpu < CPU_SETSIZE && sched_setaffinity(0, sizeof set, &set) == 0) {
      grant.cpu = cpu;
    } else {
      if (!grant.refused.empty()) grant.refused += "; ";
      grant.refused += "CPU " + std::to_string(cpu) + ": " + std::strerror(errno);
    }
  }
  if (lock_memory) {
    // malloc keeps what it gets: by default it gives the top of its heap back when enough is free (brk) and
    // maps each large block on its own (mmap, munmap on free), a system call each time, and with memory
    // locked every page of a new block is faulted in and locked there and then. Seen in the full node set:
    // brk and munmap calls of 0.2-2.9 ms inside the loop's nodes, mid-run.
    mallopt(M_TRIM_THRESHOLD, -1);
    mallopt(M_MMAP_MAX, 0);
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      grant.memory_locked = true;
    } else {
      if (!grant.refused.empty()) grant.refused += "; ";
      grant.refused += std::string("mlockall: ") + std::strerror(errno);
    }
  }
  return grant;
}

std::string set_thread_fifo_priority(int fifo_priority) {
  return set_thread_fifo_priority(pthread_self(), fifo_priority);
}

std::string set_thread_fifo_priority(pthread_t thread, int fifo_priority) {
  if (fifo_priority < 1 || fifo_priority > 99) {
    throw std::invalid_argument("thread SCHED_FIFO priority must be in 1..99, got " +
                                std::to_string(fifo_priority));
  }
  sched_param param{};
  param.sched_priority = fifo_priority;
  const int error = pthread_setschedparam(thread, SCHED_FIFO, &param);
  return error == 0
             ? std::string()
             : std::string("SCHED_FIFO ") + std::to_string(fifo_priority) + ": " + std::strerror(error);
}

}  // namespace ntvarm
