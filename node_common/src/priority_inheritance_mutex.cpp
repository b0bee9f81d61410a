#include "ntvarm/node/priority_inheritance_mutex.hpp"

#include <cerrno>
#include <system_error>

namespace ntvarm {

namespace {

void check(int error, const char* what) {
  if (error != 0) throw std::system_error(error, std::generic_category(), what);
}

}  // namespace

PriorityInheritanceMutex::PriorityInheritanceMutex() {
  pthread_mutexattr_t attributes;
  check(pthread_mutexattr_init(&attributes), "pthread_mutexattr_init");
  const int set = pthread_mutexattr_setprotocol(&attributes, PTHREAD_PRIO_INHERIT);
  const int made = set == 0 ? pthread_mutex_init(&mutex_, &attributes) : set;
  pthread_mutexattr_destroy(&attributes);
  check(made, "priority-inheritance mutex");
}

PriorityInheritanceMutex::~PriorityInheritanceMutex() { pthread_mutex_destroy(&mutex_); }

void PriorityInheritanceMutex::lock() { check(pthread_mutex_lock(&mutex_), "pthread_mutex_lock"); }

void PriorityInheritanceMutex::unlock() { pthread_mutex_unlock(&mutex_); }

bool PriorityInheritanceMutex::try_lock() {
  const int error = pthread_mutex_trylock(&mutex_);
  if (error == EBUSY) return false;
  check(error, "pthread_mutex_trylock");
  return true;
}

}  // namespace ntvarm
