// Requests (ControllerSelect, WireControl, SimControl) are re-sent until their answer is seen, so a target
// gets copies: it acts on the first copy of an id, and answers every later copy with the verdict of the
// first. Id 0 means "no id" and is never remembered.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <optional>

namespace ntvarm::node {

template <class Verdict>
class RequestLedger {
 public:
  /// Remembers the last `capacity` ids (the oldest are forgotten first).
  explicit RequestLedger(std::size_t capacity = 4096) : capacity_(capacity) {}

  /// True the first time an id is seen (the caller acts on it); a repeat returns false.
  bool first_time(std::uint64_t id) {
    if (id == 0) return true;
    if (entries_.count(id) != 0) return false;
    entries_.emplace(id, std::nullopt);
    order_.push_back(id);
    while (order_.size() > capacity_) {
      entries_.erase(order_.front());
      order_.pop_front();
    }
    return true;
  }

  /// Records the verdict of an id (the first one only: a request is decided once).
  void decide(std::uint64_t id, const Verdict& verdict) {
    if (id == 0) return;
    const auto it = entries_.find(id);
    if (it == entries_.end()) {
      first_time(id);
      entries_[id] = verdict;
    } else if (!it->second) {
      it->second = verdict;
    }
  }

  /// The verdict of an id: empty while it is pending (or was never seen).
  std::optional<Verdict> verdict(std::uint64_t id) const {
    const auto it = entries_.find(id);
    return it == entries_.end() ? std::nullopt : it->second;
  }

  std::uint64_t repeats() const { return repeats_; }
  void count_repeat() { ++repeats_; }

 private:
  std::size_t capacity_;
  std::map<std::uint64_t, std::optional<Verdict>> entries_;
  std::deque<std::uint64_t> order_;
  std::uint64_t repeats_ = 0;
};

}  // namespace ntvarm::node
