// Several named controllers of one robot, one of them driving the robot, some running in shadow, with
// switches that take effect at a step boundary. Pure (no DDS): the controller node feeds it one measured
// state per plant step and publishes what it returns.
//
// Switch (request_switch): atomic at the first step >= at_step (at_step 0 or already past: the next step).
//  - Seeded start: a controller that was updated at the previous step (it ran in shadow, or is the one being
//    blended out) is already following the measured state and is used as it is; any other is reset from the
//    measured state of the switch step, keeping its adaptation (reset(measured, false)).
//  - Blend: for blend_steps steps the applied torque is (1 - w) tau_old + w tau_new with w = j / (N + 1)
//    at the j-th step of the switch (j = 1..N), the old controller still running; then the new one alone.
//    If the old one fails during the blend, its last torque is held in the blend instead.
//  - Fallback: if the new controller throws on reset or update, or returns a non-finite torque (then or at
//    any later step while it is active), the hold controller is reset from the measured state and drives
//    the robot until the next switch; the event is recorded.
// Take-over (begin_takeover): a controller that starts while the plant applies its own hold torque (the
// node started, or restarted, while the plant held) blends from that torque law to its output over N steps,
// with the weights of a switch's blend, so the torque the plant applies does not jump at the hand-over.
// Estimates (offer_estimate): an estimate stamped k_e is applied from step k_e + L on (L =
// estimate_latency_steps) to every hosted controller that takes parameters (those whose
// takes_parameter_estimates() is true). Non-finite, wrongly sized or out-of-order estimates are ignored and
// counted.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ntvarm/control/controller.hpp"
#include "ntvarm/control/controller_factory.hpp"

namespace ntvarm::controller {

/// One hosted controller: a unique name (at most 31 characters, as the messages carry it), a type and its
/// parameters.
struct ControllerSpec {
  std::string name;
  std::string type;
  ControllerParams params;
};

struct HostConfig {
  std::vector<ControllerSpec> controllers;
  std::string active;               // must name one of `controllers`
  std::vector<std::string> shadow;  // run every step while not active (their torques are reported)
  std::uint32_t blend_steps = 0;    // used by requests that do not give their own
  std::uint64_t estimate_latency_steps = 1;
  /// The fallback is the controller named "hold": the one of `controllers` if it is there (it must be of
  /// type hold), else one built with these parameters.
  ControllerParams hold_params;
};

/// Builds one controller; throws std::invalid_argument for a bad type or parameters.
using ControllerBuilder =
    std::function<std::unique_ptr<Controller>(const std::string& type, const ControllerParams& params)>;

/// A torque as a function of the measured state (the plant's hold law, for a take-over).
using TorqueLaw = std::function<Eigen::VectorXd(const ControlInput&)>;

/// Bits of HostOutput::flags (the same values as the COMMAND_* bits of the JointCommand message).
enum CommandFlag : std::uint32_t { kFallback = 1, kBlending = 2, kStale = 4 };

struct ShadowOutput {
  std::string name;
  Eigen::VectorXd tau;  // empty when the controller failed this step
};

struct HostOutput {
  std::uint64_t step = 0;
  Eigen::VectorXd tau;
  std::string controller;  // the controller whose law produced tau (the new one while blending)
  std::uint32_t flags = 0;
  bool switched = false;  // a switch (or a fallback) took effect at this step
  std::vector<ShadowOutput> shadows;
};

struct HostEvent {
  std::uint64_t step = 0;
  std::string text;
};

/// The resolution of a switch request.
struct SwitchOutcome {
  std::uint64_t request_id = 0;
  bool accepted = false;
  std::string detail;
};

struct EstimateCounters {
  std::uint64_t offered = 0, applied = 0, rejected = 0, late = 0;
  std::optional<std::uint64_t> newest_stamp;   // newest stamp accepted
  std::optional<std::uint64_t> applied_stamp;  // stamp of the estimate in use
};

struct HostStatus {
  std::string active;    // producing the output ("hold" during a fallback)
  std::string selected;  // last controller switched to (differs from active during a fallback)
  std::string previous;
  std::uint32_t switch_count = 0;
  double adaptive_state_norm = 0.0;
  std::optional<HostEvent> last_event;
  bool fallback_active = false;
  bool blending = false;
  std::optional<std::uint64_t> pending_switch_step;
  std::uint64_t skipped_steps = 0;
  EstimateCounters estimates;
};

class ControllerHost {
 public:
  /// Throws std::invalid_argument for duplicate, empty or too long names, an unknown active or shadow
  /// name, a "hold" entry of another type, or what the builder throws.
  ControllerHost(HostConfig config, const ControllerBuilder& builder, std::size_t dof);

  /// One control period. Steps must increase (throws std::invalid_argument otherwise, and for a measured
  /// state of the wrong size or not finite: the caller screens states with valid_state() first). The
  /// per-controller dt is derived from input.time (0 right after a reset).
  HostOutput step(std::uint64_t k, const ControlInput& input);

  /// step() in two halves, for a caller that sends the command before the shadows are computed: the
  /// command of step k (shadows left empty), then the shadows of that same step, from the same input.
  /// run_shadows() throws std::invalid_argument unless k is the step command() just computed.
  HostOutput command(std::uint64_t k, const ControlInput& input);
  std::vector<ShadowOutput> run_shadows(std::uint64_t k, const ControlInput& input);

  /// For a step whose state could not be used: the hold controller's torque at the last good measured state
  /// with zero velocity (zeros before any good state), flagged fallback; nothing else is updated.
  HostOutput skip_step(std::uint64_t k);

  /// Whether q and qd have dof finite entries.
  bool valid_state(const ControlInput& input) const;

  /// Schedules a switch (replacing a pending one, which is then resolved as superseded). Returns false for
  /// an unknown name (resolved as refused at once). Every outcome is reported by take_outcomes(), a
  /// scheduled one after the step it took effect (accepted when the new controller produced a finite
  /// torque there). blend_steps empty: the configured default.
  bool request_switch(const std::string& name, std::uint64_t at_step,
                      std::optional<std::uint32_t> blend_steps = {}, std::uint64_t request_id = 0);

  /// The next `blend_steps` computed steps apply (1 - w) from(input) + w tau, w = j / (N + 1) at the j-th,
  /// tau being what the hosted controllers produce (a switch's blend included), flagged blending. A torque of
  /// `from` that is not finite or of the wrong size ends the take-over at once. blend_steps 0: nothing.
  void begin_takeover(TorqueLaw from, std::uint32_t blend_steps);
  bool taking_over() const { return takeover_law_ != nullptr; }
  /// The take-over starts again from its first weight at the next computed step (the plant still held:
  /// nothing of it was applied yet).
  void restart_takeover() { takeover_start_.reset(); }

  /// Outcomes resolved since the last call, oldest first.
  std::vector<SwitchOutcome> take_outcomes();

  /// Returns false (and counts it) when the estimate is ignored: non-finite, no hosted controller takes
  /// this size, or stamped at or before an estimate already accepted. An ignored estimate changes nothing
  /// else. A valid estimate whose step k_e + L has
  /// already been computed is applied at the next step and counted late.
  bool offer_estimate(std::uint64_t stamp_step, const Eigen::VectorXd& parameters);

  HostStatus status() const;
  const std::vector<HostEvent>& events() const { return events_; }
  std::vector<std::string> names() const;
  std::size_t dof() const { return dof_; }
  std::uint64_t estimate_latency_steps() const { return config_.estimate_latency_steps; }
  std::optional<std::uint64_t> last_step() const { return last_step_; }
  /// The hosted controller of that name (nullptr if none), for inspection.
  const Controller* find(const std::string& name) const;
  /// Sets the adaptive state of the named controller (Controller::restore_adaptive_state: a "trained"
  /// start, Section 5.3). Throws std::invalid_argument for an unknown name or a state it refuses.
  void restore_adaptive_state(const std::string& name, const Eigen::VectorXd& state);

 private:
  struct Slot {
    std::string name;
    std::unique_ptr<Controller> controller;
    bool shadow = false;
    std::optional<std::uint64_t> last_update_step;
    double last_time = 0.0;
    Eigen::VectorXd last_tau;
    std::optional<std::uint64_t> seeded_step;  // reset from the measured state at this step
    bool failing = false;                      // the last update failed (reported once per run of failures)
  };
  struct PendingSwitch {
    std::string name;
    std::uint64_t at_step = 0;
    std::uint32_t blend_steps = 0;
    std::uint64_t request_id = 0;
  };
  struct PendingEstimate {
    std::uint64_t stamp = 0;
    Eigen::VectorXd parameters;
  };

  Slot& slot(const std::string& name);
  bool warm(const Slot& s) const;
  // Updates one controller; returns its torque or an empty vector (with `error` set) when it throws or the
  // torque is not finite.
  Eigen::VectorXd run(Slot& s, std::uint64_t k, const ControlInput& input, std::string& error);
  bool seed(Slot& s, std::uint64_t k, const ControlInput& input, std::string& error);
  void apply_estimates(std::uint64_t k);
  void perform_switch(std::uint64_t k, const ControlInput& input, HostOutput& out);
  void enter_fallback(std::uint64_t k, const ControlInput& input, const std::string& why, HostOutput& out);
  void record(std::uint64_t k, std::string text);

  HostConfig config_;
  std::size_t dof_;
  std::vector<Slot> slots_;  // the hold controller is one of them
  std::string active_, selected_, previous_;
  bool fallback_ = false;
  std::uint32_t switch_count_ = 0;
  // Blend in progress: the controller blended out, the step the switch took effect and the length.
  std::optional<std::string> blend_from_;
  std::uint64_t blend_start_ = 0;
  std::uint32_t blend_steps_ = 0;
  std::optional<PendingSwitch> pending_;
  std::optional<SwitchOutcome> switch_in_progress_;  // resolved once the new controller's first update ran
  std::vector<SwitchOutcome> outcomes_;
  std::vector<PendingEstimate> estimates_;  // offered, not yet applied, in stamp order
  EstimateCounters estimate_counters_;
  std::vector<HostEvent> events_;
  std::optional<std::uint64_t> last_step_;      // last step seen (computed or skipped)
  std::optional<std::uint64_t> last_computed_;  // last step computed by command()
  // The computed step before the one being computed: a controller updated there is warm (its dt runs on).
  std::optional<std::uint64_t> computed_before_;
  std::optional<std::uint64_t> shadows_due_;  // the step command() computed and whose shadows have not run
  Eigen::VectorXd last_good_q_, last_applied_;
  // Take-over in progress: the law blended out, its length and the first step it applied to.
  TorqueLaw takeover_law_;
  std::uint32_t takeover_steps_ = 0;
  std::optional<std::uint64_t> takeover_start_;
  std::uint64_t skipped_ = 0;
};

}  // namespace ntvarm::controller
