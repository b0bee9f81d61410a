#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <vector>

#include "ntvarm/transport/handle.hpp"
#include "ntvarm/transport/participant.hpp"
#include "ntvarm/transport/reader.hpp"

namespace ntvarm::transport {

// Blocks until attached readers hold unread samples, wake() is called, or a timeout passes. Each attached
// reader is identified by a caller-chosen token >= 0. Move-only; wake() may be called from any thread.
class WaitSet {
 public:
  static constexpr std::int64_t kWakeToken = -1;

  explicit WaitSet(const Participant& participant);
  WaitSet(const WaitSet&) = delete;
  WaitSet& operator=(const WaitSet&) = delete;
  WaitSet(WaitSet&&) noexcept = default;
  WaitSet& operator=(WaitSet&&) noexcept = default;

  // Throws std::invalid_argument for a negative or already used token.
  void attach(const ReaderBase& reader, std::int64_t token);
  void detach(std::int64_t token);

  // The tokens of the readers with unread samples (and kWakeToken after wake(), which it then clears); empty
  // when the timeout passed first.
  std::vector<std::int64_t> wait(std::chrono::nanoseconds timeout);
  void wake() const;

 private:
  // Declared so the waitset is deleted before the conditions attached to it.
  detail::HandlePtr guard_;
  std::map<std::int64_t, detail::HandlePtr> attached_;
  detail::HandlePtr waitset_;
};

}  // namespace ntvarm::transport
