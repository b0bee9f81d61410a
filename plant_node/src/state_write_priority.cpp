#include "ntvarm/plant/state_write_priority.hpp"

#include <spdlog/spdlog.h>

#include "ntvarm/node/realtime_setup.hpp"

namespace ntvarm::plant {

StateWritePriority::StateWritePriority(int node_priority, int requested, std::string node_name)
    : node_priority_(node_priority),
      requested_(requested),
      effective_(node_priority),
      node_name_(std::move(node_name)) {}

void StateWritePriority::bind_to_calling_thread() {
  stepping_thread_ = pthread_self();
  effective_ = node_priority_;
  if (node_priority_ == 0 || requested_ == 0 || requested_ == node_priority_) return;
  std::string refused = set_thread_fifo_priority(requested_);
  if (refused.empty()) refused = set_thread_fifo_priority(node_priority_);
  if (refused.empty()) {
    effective_ = requested_;
  } else {
    spdlog::info("{}: writing the state at priority {}: {}", node_name_, node_priority_, refused);
  }
}

void StateWritePriority::lower() {
  set_thread_fifo_priority(effective_);
  lowered_ = true;
}

void StateWritePriority::restore() {
  if (lowered_.exchange(false)) set_thread_fifo_priority(node_priority_);
}

void StateWritePriority::command_answered() {
  if (lowered_.exchange(false)) set_thread_fifo_priority(stepping_thread_, node_priority_);
}

}  // namespace ntvarm::plant
