#include "ntvarm/transport/waitset.hpp"

#include <dds/dds.h>

#include <stdexcept>
#include <string>

#include "ntvarm/transport/error.hpp"

namespace ntvarm::transport {

WaitSet::WaitSet(const Participant& participant)
    : guard_(detail::adopt(dds_create_guardcondition(participant.handle()->entity()), "create_guardcondition",
                           {participant.handle()})),
      waitset_(detail::adopt(dds_create_waitset(participant.handle()->entity()), "create_waitset",
                             {participant.handle()})) {
  check_return(dds_waitset_attach(waitset_->entity(), guard_->entity(), kWakeToken),
               "waitset_attach (guard)");
}

void WaitSet::attach(const ReaderBase& reader, std::int64_t token) {
  if (token < 0)
    throw std::invalid_argument("WaitSet::attach: token must be >= 0, got " + std::to_string(token));
  if (attached_.contains(token)) {
    throw std::invalid_argument("WaitSet::attach: token " + std::to_string(token) + " is already attached");
  }
  check_return(dds_waitset_attach(waitset_->entity(), reader.unread_condition_->entity(), token),
               "waitset_attach for '" + reader.topic_name() + "'");
  attached_.emplace(token, reader.unread_condition_);
}

void WaitSet::detach(std::int64_t token) {
  const auto it = attached_.find(token);
  if (it == attached_.end()) {
    throw std::invalid_argument("WaitSet::detach: token " + std::to_string(token) + " is not attached");
  }
  check_return(dds_waitset_detach(waitset_->entity(), it->second->entity()), "waitset_detach");
  attached_.erase(it);
}

std::vector<std::int64_t> WaitSet::wait(std::chrono::nanoseconds timeout) {
  std::vector<dds_attach_t> triggered(attached_.size() + 1);
  const dds_duration_t relative = timeout.count() < 0 ? 0 : timeout.count();
  const dds_return_t n = dds_waitset_wait(waitset_->entity(), triggered.data(), triggered.size(), relative);
  check_return(n, "waitset_wait");
  std::vector<std::int64_t> tokens;
  tokens.reserve(static_cast<std::size_t>(n));
  for (dds_return_t i = 0; i < n && static_cast<std::size_t>(i) < triggered.size(); ++i) {
    const std::int64_t token = triggered[static_cast<std::size_t>(i)];
    if (token == kWakeToken) {
      bool was_set = false;
      check_return(dds_take_guardcondition(guard_->entity(), &was_set), "take_guardcondition");
    }
    tokens.push_back(token);
  }
  return tokens;
}

void WaitSet::wake() const {
  check_return(dds_set_guardcondition(guard_->entity(), true), "set_guardcondition");
}

}  // namespace ntvarm::transport
