// Pairs the measured state of each plant step with the torque applied during that step (the selected
// source's command answering it), so the estimator sees (q_k, qd_k, tau_k) in step order.
//
// States and commands come from one writer each, and DDS keeps each writer's order, so once the pair of
// step j is complete, everything of the steps before j that will ever arrive has arrived: a step below j
// still incomplete is skipped (counted as missing) instead of being waited for. A duplicate, an old step,
// a vector of the wrong size or a non-finite value is counted and dropped; nothing throws.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <optional>
#include <vector>

namespace ntvarm::estimator {

struct SamplePair {
  std::uint64_t step = 0;
  Eigen::VectorXd q, qd, tau;
};

struct PairingCounts {
  std::uint64_t states = 0, commands = 0, pairs = 0;
  std::uint64_t duplicates = 0;  // a second state or command for a step already held or released
  std::uint64_t old = 0;         // for a step at or below the last released one
  std::uint64_t bad_size = 0, not_finite = 0;
  std::uint64_t missing = 0;  // steps skipped because their state or command never came
};

class SamplePairing {
 public:
  explicit SamplePairing(Eigen::Index dof);

  void offer_state(std::uint64_t step, const Eigen::Ref<const Eigen::VectorXd>& q,
                   const Eigen::Ref<const Eigen::VectorXd>& qd);
  void offer_command(std::uint64_t step, const Eigen::Ref<const Eigen::VectorXd>& tau);

  /// The complete pairs in step order (each released once); skips the incomplete steps below them.
  std::vector<SamplePair> take_ready();

  const PairingCounts& counts() const { return counts_; }
  std::optional<std::uint64_t> last_released() const { return last_released_; }

 private:
  struct Pending {
    std::optional<Eigen::VectorXd> q, qd, tau;
  };
  bool acceptable(std::uint64_t step, const Eigen::Ref<const Eigen::VectorXd>& a,
                  const Eigen::Ref<const Eigen::VectorXd>* b);

  Eigen::Index dof_;
  std::map<std::uint64_t, Pending> pending_;
  std::optional<std::uint64_t> last_released_;
  PairingCounts counts_;
};

}  // namespace ntvarm::estimator
