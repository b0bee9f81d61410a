#include "ntvarm/estimator/sample_pairing.hpp"

#include <stdexcept>

namespace ntvarm::estimator {

SamplePairing::SamplePairing(Eigen::Index dof) : dof_(dof) {
  if (dof < 1) throw std::invalid_argument("SamplePairing: the robot needs at least one joint");
}

bool SamplePairing::acceptable(std::uint64_t step, const Eigen::Ref<const Eigen::VectorXd>& a,
                               const Eigen::Ref<const Eigen::VectorXd>* b) {
  if (last_released_ && step <= *last_released_) {
    ++counts_.old;
    return false;
  }
  if (a.size() != dof_ || (b && b->size() != dof_)) {
    ++counts_.bad_size;
    return false;
  }
  if (!a.allFinite() || (b && !b->allFinite())) {
    ++counts_.not_finite;
    return false;
  }
  return true;
}

void SamplePairing::offer_state(std::uint64_t step, const Eigen::Ref<const Eigen::VectorXd>& q,
                                const Eigen::Ref<const Eigen::VectorXd>& qd) {
  ++counts_.states;
  if (!acceptable(step, q, &qd)) return;
  Pending& p = pending_[step];
  if (p.q) {
    ++counts_.duplicates;
    return;
  }
  p.q = q;
  p.qd = qd;
}

void SamplePairing::offer_command(std::uint64_t step, const Eigen::Ref<const Eigen::VectorXd>& tau) {
  ++counts_.commands;
  if (!acceptable(step, tau, nullptr)) return;
  Pending& p = pending_[step];
  if (p.tau) {
    ++counts_.duplicates;
    return;
  }
  p.tau = tau;
}

std::vector<SamplePair> SamplePairing::take_ready() {
  std::vector<SamplePair> out;
  // The newest complete step: everything incomplete below it is given up (see the header).
  std::optional<std::uint64_t> newest_complete;
  for (auto it = pending_.rbegin(); it != pending_.rend(); ++it) {
    if (it->second.q && it->second.tau) {
      newest_complete = it->first;
      break;
    }
  }
  if (!newest_complete) return out;
  std::uint64_t expected = last_released_ ? *last_released_ + 1 : pending_.begin()->first;
  for (auto it = pending_.begin(); it != pending_.end() && it->first <= *newest_complete;) {
    const std::uint64_t step = it->first;
    if (step > expected) counts_.missing += step - expected;
    if (it->second.q && it->second.tau) {
      out.push_back(
          SamplePair{step, std::move(*it->second.q), std::move(*it->second.qd), std::move(*it->second.tau)});
      ++counts_.pairs;
    } else {
      ++counts_.missing;
    }
    last_released_ = step;
    expected = step + 1;
    it = pending_.erase(it);
  }
  return out;
}

}  // namespace ntvarm::estimator
