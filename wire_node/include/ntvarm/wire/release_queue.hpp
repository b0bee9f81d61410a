// A timer queue for realtime links: samples wait here until their due time (receive time + drawn delay) and
// leave in order of due time, ties in order of arrival (so a duplicate leaves right after its original).
#pragma once

#include <cstdint>
#include <iterator>
#include <map>
#include <optional>
#include <utility>

namespace ntvarm::wire {

template <class Payload>
class ReleaseQueue {
 public:
  void push(std::int64_t due_ns, Payload payload) {
    queue_.emplace(std::make_pair(due_ns, counter_++), std::move(payload));
  }

  /// The earliest due time, if any sample waits.
  std::optional<std::int64_t> next_due() const {
    if (queue_.empty()) return std::nullopt;
    return queue_.begin()->first.first;
  }

  /// Removes and returns the earliest sample if it is due at `now_ns`.
  std::optional<Payload> pop_due(std::int64_t now_ns) {
    if (queue_.empty() || queue_.begin()->first.first > now_ns) return std::nullopt;
    Payload p = std::move(queue_.begin()->second);
    queue_.erase(queue_.begin());
    return p;
  }

  std::size_t size() const { return queue_.size(); }
  bool empty() const { return queue_.empty(); }

 private:
  std::map<std::pair<std::int64_t, std::uint64_t>, Payload> queue_;
  std::uint64_t counter_ = 0;
};

}  // namespace ntvarm::wire
