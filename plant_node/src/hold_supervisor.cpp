#include "ntvarm/plant/hold_supervisor.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

namespace ntvarm::plant {

HoldSupervisor::HoldSupervisor(int hold_after, std::string node_name)
    : hold_after_(static_cast<std::uint64_t>(std::max(1, hold_after))), node_name_(std::move(node_name)) {}

HoldSupervisor::Change HoldSupervisor::period_missed(std::uint64_t step) {
  ++missed_in_a_row_;
  ++missed_total_;
  spdlog::debug("{}: no valid command for step {} ({} in a row)", node_name_, step, missed_in_a_row_);
  if (active_ || missed_in_a_row_ < hold_after_) return Change::none;
  active_ = true;
  ++engagements_;
  episodes_.push_back({last_commanded_step_, step, 0});
  spdlog::warn("{}: no valid command for {} periods at step {}: safe hold engaged", node_name_,
               missed_in_a_row_, step);
  return Change::engaged;
}

HoldSupervisor::Change HoldSupervisor::command_arrived(std::uint64_t step) {
  missed_in_a_row_ = 0;
  last_commanded_step_ = step;
  if (!active_) return Change::none;
  active_ = false;
  episodes_.back().released_step = step;
  spdlog::info("{}: valid commands are back at step {}: safe hold released", node_name_, step);
  return Change::released;
}

}  // namespace ntvarm::plant
