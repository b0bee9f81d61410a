#pragma once

#include <chrono>
#include <thread>

namespace ntvarm::transport::detail {

// Polls done() every millisecond until it holds or the timeout passes; returns its last value. Discovery has
// no cheaper blocking primitive for "at least N matched" that works for readers and writers alike.
template <class Done>
bool poll_until(Done&& done, std::chrono::nanoseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

}  // namespace ntvarm::transport::detail
