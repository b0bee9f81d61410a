// When the safe hold engages and releases: after PlantOptions::hold_after consecutive periods without a valid
// command it engages, and the next valid command releases it. Records each episode for the summary. What the
// hold applies is SafeHold's.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ntvarm/plant/plant_summary.hpp"

namespace ntvarm::plant {

class HoldSupervisor {
 public:
  enum class Change { none, engaged, released };

  HoldSupervisor(int hold_after, std::string node_name);

  /// The period of `step` ended without a valid command.
  Change period_missed(std::uint64_t step);
  /// A valid command answered `step`.
  Change command_arrived(std::uint64_t step);

  bool active() const { return active_; }
  std::uint64_t missed_periods() const { return missed_total_; }
  std::uint64_t engagements() const { return engagements_; }
  const std::vector<PlantSummary::HoldEpisode>& episodes() const { return episodes_; }

 private:
  std::uint64_t hold_after_;
  std::string node_name_;
  bool active_ = false;
  std::uint64_t missed_in_a_row_ = 0, missed_total_ = 0, engagements_ = 0, last_commanded_step_ = 0;
  std::vector<PlantSummary::HoldEpisode> episodes_;
};

}  // namespace ntvarm::plant
