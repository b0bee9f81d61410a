#include "ntvarm/controller/controller_host.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>

#include "ntvarm/model/model.hpp"

namespace ntvarm::controller {

namespace {

constexpr const char* kHoldName = "hold";
constexpr std::size_t kMaxNameLength = 31;  // string<32> in JointCommand/ControllerStatus

std::string fail(const std::string& what) { return "ControllerHost: " + what; }

}  // namespace

ControllerHost::ControllerHost(HostConfig config, const ControllerBuilder& builder, std::size_t dof)
    : config_(std::move(config)), dof_(dof) {
  if (dof_ == 0) throw std::invalid_argument(fail("the robot has no joints"));
  if (config_.controllers.empty()) throw std::invalid_argument(fail("no controllers configured"));
  std::set<std::string> seen;
  bool has_hold = false;
  for (const ControllerSpec& spec : config_.controllers) {
    if (spec.name.empty() || spec.name.size() > kMaxNameLength) {
      throw std::invalid_argument(fail("controller name '" + spec.name + "' must have 1 to " +
                                       std::to_string(kMaxNameLength) + " characters"));
    }
    if (!seen.insert(spec.name).second)
      throw std::invalid_argument(fail("duplicate controller name '" + spec.name + "'"));
    if (spec.name == kHoldName) {
      if (spec.type != "hold") {
        throw std::invalid_argument(
            fail("the name 'hold' is reserved for the fallback (type hold), not type '" + spec.type + "'"));
      }
      has_hold = true;
    }
    Slot s;
    s.name = spec.name;
    try {
      s.controller = builder(spec.type, spec.params);
    } catch (const std::exception& e) {
      throw std::invalid_argument(fail("controller '" + spec.name + "': " + e.what()));
    }
    if (!s.controller)
      throw std::invalid_argument(fail("controller '" + spec.name + "': builder returned nothing"));
    slots_.push_back(std::move(s));
  }
  if (!has_hold) {
    Slot s;
    s.name = kHoldName;
    s.controller = builder("hold", config_.hold_params);
    slots_.push_back(std::move(s));
  }
  if (!seen.contains(config_.active)) {
    throw std::invalid_argument(fail("active controller '" + config_.active + "' is not configured"));
  }
  for (const std::string& name : config_.shadow) {
    if (!seen.contains(name))
      throw std::invalid_argument(fail("shadow controller '" + name + "' is not configured"));
    slot(name).shadow = true;
  }
  active_ = selected_ = config_.active;
}

ControllerHost::Slot& ControllerHost::slot(const std::string& name) {
  for (Slot& s : slots_) {
    if (s.name == name) return s;
  }
  throw std::logic_error(fail("no controller '" + name + "'"));  // names are checked before
}

const Controller* ControllerHost::find(const std::string& name) const {
  for (const Slot& s : slots_) {
    if (s.name == name) return s.controller.get();
  }
  return nullptr;
}

void ControllerHost::restore_adaptive_state(const std::string& name, const Eigen::VectorXd& state) {
  for (Slot& s : slots_) {
    if (s.name == name) {
      s.controller->restore_adaptive_state(state);
      return;
    }
  }
  throw std::invalid_argument("no controller named '" + name + "' to restore an adaptive state into");
}

std::vector<std::string> ControllerHost::names() const {
  std::vector<std::string> out;
  for (const Slot& s : slots_) out.push_back(s.name);
  return out;
}

bool ControllerHost::valid_state(const ControlInput& input) const {
  const auto n = static_cast<Eigen::Index>(dof_);
  return input.q.size() == n && input.qd.size() == n && input.q.allFinite() && input.qd.allFinite() &&
         std::isfinite(input.time);
}

bool ControllerHost::warm(const Slot& s) const {
  return s.last_update_step && computed_before_ && *s.last_update_step == *computed_before_;
}

void ControllerHost::record(std::uint64_t k, std::string text) { events_.push_back({k, std::move(text)}); }

bool ControllerHost::seed(Slot& s, std::uint64_t k, const ControlInput& input, std::string& error) {
  try {
    s.controller->reset(input, false);
  } catch (const std::exception& e) {
    error = std::string("reset failed: ") + e.what();
    s.last_update_step.reset();
    return false;
  }
  s.last_update_step.reset();  // the first update after a reset has dt = 0
  s.seeded_step = k;
  return true;
}

Eigen::VectorXd ControllerHost::run(Slot& s, std::uint64_t k, const ControlInput& input, std::string& error) {
  ControlInput in = input;
  in.dt = warm(s) ? std::max(0.0, input.time - s.last_time) : 0.0;
  Eigen::VectorXd tau;
  try {
    tau = s.controller->update(in);
  } catch (const std::exception& e) {
    error = std::string("update threw: ") + e.what();
    s.last_update_step.reset();
    return {};
  }
  if (tau.size() != static_cast<Eigen::Index>(dof_)) {
    error = "returned " + std::to_string(tau.size()) + " torques for " + std::to_string(dof_) + " joints";
    s.last_update_step.reset();
    return {};
  }
  if (!tau.allFinite()) {
    error = "returned a non-finite torque";
    s.last_update_step.reset();
    return {};
  }
  s.last_update_step = k;
  s.last_time = input.time;
  s.last_tau = tau;
  return tau;
}

bool ControllerHost::request_switch(const std::string& name, std::uint64_t at_step,
                                    std::optional<std::uint32_t> blend_steps, std::uint64_t request_id) {
  if (!find(name)) {
    std::string list;
    for (const auto& n : names()) list += (list.empty() ? "" : ", ") + n;
    outcomes_.push_back({request_id, false, "unknown controller '" + name + "' (hosted: " + list + ")"});
    return false;
  }
  if (pending_) {
    outcomes_.push_back({pending_->request_id, false, "superseded by request " + std::to_string(request_id)});
  }
  const std::uint64_t next = last_step_ ? *last_step_ + 1 : 0;
  pending_ =
      PendingSwitch{name, std::max(at_step, next), blend_steps.value_or(config_.blend_steps), request_id};
  return true;
}

void ControllerHost::begin_takeover(TorqueLaw from, std::uint32_t blend_steps) {
  if (blend_steps == 0 || !from) return;
  takeover_law_ = std::move(from);
  takeover_steps_ = blend_steps;
  takeover_start_.reset();
}

std::vector<SwitchOutcome> ControllerHost::take_outcomes() {
  std::vector<SwitchOutcome> out;
  out.swap(outcomes_);
  return out;
}

bool ControllerHost::offer_estimate(std::uint64_t stamp_step, const Eigen::VectorXd& parameters) {
  EstimateCounters& c = estimate_counters_;
  ++c.offered;
  // Every check comes before the stamp is recorded: a refused estimate must not decide which later ones
  // are taken (one bad stamp would otherwise shut out every legitimate estimate after it).
  if (c.newest_stamp && stamp_step <= *c.newest_stamp) {
    ++c.rejected;  // out of order or repeated: applying it would undo a newer one
    return false;
  }
  if (!parameters.allFinite()) {
    ++c.rejected;
    return false;
  }
  const auto n = static_cast<Eigen::Index>(dof_);
  bool size_ok = parameters.size() == kParametersPerLink * n;
  for (const Slot& s : slots_) {
    if (s.controller->takes_parameter_estimates())
      size_ok = size_ok || s.controller->accepts_estimate_size(parameters.size());
  }
  if (!size_ok) {
    ++c.rejected;
    return false;
  }
  c.newest_stamp = stamp_step;
  if (last_computed_ && stamp_step + config_.estimate_latency_steps <= *last_computed_) ++c.late;
  estimates_.push_back({stamp_step, parameters});
  return true;
}

void ControllerHost::apply_estimates(std::uint64_t k) {
  EstimateCounters& c = estimate_counters_;
  while (!estimates_.empty() && estimates_.front().stamp + config_.estimate_latency_steps <= k) {
    const PendingEstimate e = std::move(estimates_.front());
    estimates_.erase(estimates_.begin());
    bool taken = false, refused = false;
    for (Slot& s : slots_) {
      if (!s.controller->takes_parameter_estimates()) continue;
      std::string why;
      if (s.controller->set_parameter_estimate(e.parameters, why)) {
        taken = true;
      } else {
        refused = true;
        record(k, "controller '" + s.name + "' refused the estimate of step " + std::to_string(e.stamp) +
                      ": " + why);
      }
    }
    if (refused) ++c.rejected;
    if (taken) {
      ++c.applied;
      c.applied_stamp = e.stamp;
    }
  }
}

void ControllerHost::enter_fallback(std::uint64_t k, const ControlInput& input, const std::string& why,
                                    HostOutput& out) {
  Slot& hold = slot(kHoldName);
  std::string error;
  seed(hold, k, input, error);  // cannot fail: the measured state was screened
  if (!fallback_) previous_ = active_;
  fallback_ = true;
  active_ = kHoldName;
  blend_from_.reset();
  ++switch_count_;
  record(k, why + "; hold active");
  out.switched = true;
}

void ControllerHost::perform_switch(std::uint64_t k, const ControlInput& input, HostOutput& out) {
  const PendingSwitch p = *pending_;
  pending_.reset();
  if (p.name == active_) {
    outcomes_.push_back({p.request_id, true, "'" + p.name + "' is already active"});
    return;
  }
  Slot& target = slot(p.name);
  const std::string from = active_;
  std::string error;
  if (!warm(target) && !seed(target, k, input, error)) {
    const std::string why = "switch to '" + p.name + "' at step " + std::to_string(k) + " failed: " + error;
    outcomes_.push_back({p.request_id, false, why});
    if (!fallback_) {
      enter_fallback(k, input, why, out);
    } else {
      record(k, why);
    }
    return;
  }
  previous_ = from;
  active_ = selected_ = p.name;
  fallback_ = false;
  ++switch_count_;
  blend_from_.reset();
  if (p.blend_steps > 0) {
    blend_from_ = from;
    blend_start_ = k;
    blend_steps_ = p.blend_steps;
  }
  record(k, "switch from '" + from + "' to '" + p.name + "' at step " + std::to_string(k) + " (blend " +
                std::to_string(p.blend_steps) + ")");
  switch_in_progress_ =
      SwitchOutcome{p.request_id, true, "'" + p.name + "' active from step " + std::to_string(k)};
  out.switched = true;
}

HostOutput ControllerHost::step(std::uint64_t k, const ControlInput& input) {
  HostOutput out = command(k, input);
  out.shadows = run_shadows(k, input);
  return out;
}

HostOutput ControllerHost::command(std::uint64_t k, const ControlInput& input) {
  if (last_step_ && k <= *last_step_) {
    throw std::invalid_argument(
        fail("step " + std::to_string(k) + " does not follow step " + std::to_string(*last_step_)));
  }
  if (!valid_state(input))
    throw std::invalid_argument(fail("measured state of step " + std::to_string(k) + " is unusable"));
  HostOutput out;
  out.step = k;
  computed_before_ = last_computed_;
  shadows_due_.reset();
  apply_estimates(k);
  if (pending_ && pending_->at_step <= k) perform_switch(k, input, out);

  Slot* active = &slot(active_);
  std::string error;
  Eigen::VectorXd tau;
  // First step, or the controller missed the previous one: start it from the measured state.
  const bool ready = warm(*active) || active->seeded_step == k || seed(*active, k, input, error);
  if (ready) tau = run(*active, k, input, error);
  if (tau.size() == 0) {
    const std::string why = "'" + active_ + "' failed at step " + std::to_string(k) + ": " + error;
    if (switch_in_progress_) {
      switch_in_progress_->accepted = false;
      switch_in_progress_->detail = why;
    }
    if (active_ == kHoldName) {
      // The fallback itself failed (cannot happen with a screened state): command nothing rather than stop.
      record(k, why);
      tau = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(dof_));
    } else {
      enter_fallback(k, input, why, out);
      active = &slot(active_);
      tau = run(*active, k, input, error);
      if (tau.size() == 0) {
        record(k, "hold failed at step " + std::to_string(k) + ": " + error);
        tau = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(dof_));
      }
    }
  }
  if (switch_in_progress_) {
    outcomes_.push_back(*switch_in_progress_);
    switch_in_progress_.reset();
  }
  if (blend_from_ && k >= blend_start_ + blend_steps_) blend_from_.reset();
  if (blend_from_) {
    Slot& old = slot(*blend_from_);
    Eigen::VectorXd old_tau;
    if (old.last_update_step != k) old_tau = run(old, k, input, error);
    if (old_tau.size() == 0) {
      // The old controller failed during the blend: blend from its last torque instead.
      old_tau = old.last_tau.size() == tau.size()    ? old.last_tau
                : last_applied_.size() == tau.size() ? last_applied_
                                                     : tau;
    }
    const double w = static_cast<double>(k - blend_start_ + 1) / static_cast<double>(blend_steps_ + 1);
    tau = (1.0 - w) * old_tau + w * tau;
    out.flags |= kBlending;
  }
  if (takeover_law_) {
    if (!takeover_start_) takeover_start_ = k;
    const std::uint64_t j = k - *takeover_start_ + 1;
    Eigen::VectorXd from;
    if (j <= takeover_steps_) from = takeover_law_(input);
    if (from.size() == tau.size() && from.allFinite()) {
      const double w = static_cast<double>(j) / static_cast<double>(takeover_steps_ + 1);
      tau = (1.0 - w) * from + w * tau;
      out.flags |= kBlending;
    }
    if (j >= takeover_steps_ || from.size() != tau.size() || !from.allFinite()) {
      takeover_law_ = nullptr;
      takeover_start_.reset();
    }
  }
  if (fallback_) out.flags |= kFallback;
  out.tau = tau;
  out.controller = active_;

  last_step_ = last_computed_ = k;
  last_good_q_ = input.q;
  last_applied_ = out.tau;
  shadows_due_ = k;
  return out;
}

std::vector<ShadowOutput> ControllerHost::run_shadows(std::uint64_t k, const ControlInput& input) {
  if (shadows_due_ != k) {
    throw std::invalid_argument(fail("shadows of step " + std::to_string(k) +
                                     " asked for, but that step's command was not just computed"));
  }
  shadows_due_.reset();
  std::vector<ShadowOutput> shadows;
  for (Slot& s : slots_) {
    if (!s.shadow || s.name == active_ || s.last_update_step == k) continue;
    ShadowOutput shadow{s.name, {}};
    std::string why;
    const bool seeded = warm(s) || s.seeded_step == k || seed(s, k, input, why);
    if (seeded) shadow.tau = run(s, k, input, why);
    if (shadow.tau.size() == 0 && !s.failing) {
      record(k, "shadow '" + s.name + "' failed at step " + std::to_string(k) + ": " + why);
    }
    s.failing = shadow.tau.size() == 0;
    shadows.push_back(std::move(shadow));
  }
  return shadows;
}

HostOutput ControllerHost::skip_step(std::uint64_t k) {
  if (last_step_ && k <= *last_step_) {
    throw std::invalid_argument(
        fail("step " + std::to_string(k) + " does not follow step " + std::to_string(*last_step_)));
  }
  ++skipped_;
  last_step_ = k;
  HostOutput out;
  out.step = k;
  out.controller = kHoldName;
  out.flags = kFallback | kStale;
  const auto n = static_cast<Eigen::Index>(dof_);
  out.tau = Eigen::VectorXd::Zero(n);
  if (last_good_q_.size() == n) {
    // Called directly, not through run(): the hold controller's bookkeeping (and, during a fallback, the
    // position it holds) stays as it is.
    ControlInput at_rest;
    at_rest.q = last_good_q_;
    at_rest.qd = Eigen::VectorXd::Zero(n);
    try {
      Controller& hold = *slot(kHoldName).controller;
      if (!fallback_) hold.reset(at_rest, false);
      const Eigen::VectorXd tau = hold.update(at_rest);
      if (tau.size() == n && tau.allFinite()) out.tau = tau;
    } catch (const std::exception& e) {
      record(k, std::string("hold failed on a skipped step: ") + e.what());
    }
  }
  last_applied_ = out.tau;
  return out;
}

HostStatus ControllerHost::status() const {
  HostStatus s;
  s.active = active_;
  s.selected = selected_;
  s.previous = previous_;
  s.switch_count = switch_count_;
  if (const Controller* c = find(active_)) s.adaptive_state_norm = c->adaptive_state_norm();
  if (!events_.empty()) s.last_event = events_.back();
  s.fallback_active = fallback_;
  s.blending = blend_from_.has_value();
  if (pending_) s.pending_switch_step = pending_->at_step;
  s.skipped_steps = skipped_;
  s.estimates = estimate_counters_;
  return s;
}

}  // namespace ntvarm::controller
