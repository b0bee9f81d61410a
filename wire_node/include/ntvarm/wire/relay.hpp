// One relayed topic in one direction on the DDS bus: reads the input topic, impairs, writes the output topic.
// JointState and JointCommand relays impair (LoopRelay); others pass samples on as they are.
//
// Start-up order (so a lockstep plant never starts before the far side can answer): a relay creates its
// reader and, for the state direction, its writer behind the wire at construction; the writer toward the
// plant (command direction) only in open_plant_side(), which the node calls once the far side is there. The
// plant counts command writers before its step 0, so it waits for the wire, and the wire waits for the
// nodes behind it.
//
// Run-time changes (request_change) take effect before the first input of step >= at_step (at once for
// at_step 0), so a change scheduled for a step keeps a lockstep run deterministic. Scheduled changes apply in
// step order whatever order they were requested in, each to the settings in force at its step.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ntvarm/node/latency_histogram.hpp"
#include "ntvarm/transport/participant.hpp"
#include "ntvarm/transport/published_counts.hpp"
#include "ntvarm/transport/reader.hpp"
#include "ntvarm/wire/impairment_settings.hpp"
#include "ntvarm/wire/relay_counters.hpp"
#include "ntvarm/wire/wire_config.hpp"

namespace ntvarm::wire {

struct ChangeRequest {
  std::uint64_t request_id = 0;
  bool reset = false;         // start from no impairment instead of the active settings
  std::string settings;       // "key=value,..."
  std::uint64_t at_step = 0;  // 0: at once
};

/// What the relay tells about itself (the content of a WireStatus, without the node name).
struct RelayStatus {
  std::uint64_t newest_step = 0;
  RelayCounters counters;
  ImpairmentSettings active;
  std::uint32_t change_count = 0;
  std::uint64_t last_request_id = 0;
  bool last_request_accepted = false;
  std::string last_change;
  // Realtime: how much later than (send time + drawn delay) samples left, microseconds: the node's wake-up
  // latency, or the hop into the wire when it took longer than the delay. samples, mean, stddev, p50, p99 are
  // over the samples that left within kLateReleaseUs (the others are in late_releases); max over all.
  struct Lateness {
    std::uint64_t samples = 0;
    double mean_us = 0.0, stddev_us = 0.0, p50_us = 0.0, p99_us = 0.0, max_us = 0.0;
  } lateness;
  // The samples that left more than kLateRelease late (the machine did not run the wire, or the sender, for
  // that long), at most kMaxLateReleases of them, so an analysis can tell the link from the machine.
  struct LateRelease {
    std::uint64_t step = 0;
    double late_us = 0.0;
  };
  static constexpr double kLateReleaseUs = 20e3;
  static constexpr std::size_t kMaxLateReleases = 1000;
  std::vector<LateRelease> late_releases;
};

class Relay {
 public:
  /// Called whenever the status should be published: after a change is applied or scheduled, and in
  /// lockstep every status_every inputs (inside the input's handling, so its counts are deterministic).
  using StatusHook = std::function<void(const Relay&)>;

  Relay(const WireConfig& config, const RelaySpec& spec);
  virtual ~Relay() = default;
  Relay(const Relay&) = delete;
  Relay& operator=(const Relay&) = delete;

  const RelaySpec& spec() const { return spec_; }
  const std::string& input_topic() const { return input_topic_; }
  const std::string& output_topic() const { return output_topic_; }
  RelayStatus status() const;
  const ImpairmentSettings& active() const { return active_; }
  void set_status_hook(StatusHook hook) { hook_ = std::move(hook); }

  /// The reader to attach to the node's WaitSet.
  virtual const transport::ReaderBase& input() const = 0;
  /// Calls `callback` from DDS's receive thread as inputs arrive (empty: no more calls); see
  /// transport::ReaderBase::set_data_listener.
  virtual void set_input_listener(std::function<void()> callback) = 0;
  /// Whether at least `expect` peers are matched behind the wire (readers of the output for the state
  /// direction, writers of the input for the command direction).
  virtual bool far_side_ready(int expect) const = 0;
  virtual void open_plant_side() = 0;
  /// The output writer (null: the plant side is not open yet), to check whose readers it matched.
  virtual const transport::WriterBase* output() const = 0;
  /// Takes and handles every waiting input; `now_ns` is the steady clock.
  virtual void take(std::int64_t now_ns) = 0;
  /// Realtime: writes every sample due at now_ns.
  virtual void release(std::int64_t now_ns) = 0;
  virtual std::optional<std::int64_t> next_due() const = 0;
  /// Adds what the output writer has written (nothing before the plant side opened).
  virtual void count_published(transport::PublishedCounts& counts) const = 0;

  /// Validates the request at once; refused requests are answered (status hook) with the reason. Accepted
  /// ones apply at their step.
  void request_change(const ChangeRequest& request);

 protected:
  /// Applies the scheduled changes due before an input of `step` is handled.
  void apply_due_changes(std::uint64_t step);
  virtual void reconfigure(const ImpairmentSettings& settings) = 0;
  void notify() const {
    if (hook_) hook_(*this);
  }
  /// After an input of `step` was handled (counted in counters_.received): lockstep publishes every
  /// status_every inputs.
  void input_done(std::uint64_t step);

  const WireConfig& config_;
  RelaySpec spec_;
  std::string input_topic_, output_topic_;
  RelayCounters counters_;
  std::uint64_t newest_step_ = 0;
  /// Realtime: records how late a released sample left (see RelayStatus::lateness).
  void note_lateness(std::uint64_t step, double late_us);

  // Realtime: the samples that left within kLateReleaseUs, in constant memory (a soak releases millions).
  LatencyHistogram lateness_us_;
  double longest_lateness_us_ = 0.0;
  std::vector<RelayStatus::LateRelease> late_releases_;

 private:
  struct Scheduled {
    ChangeRequest request;
  };
  ImpairmentSettings settings_after(const ChangeRequest& request,
                                    std::vector<Scheduled>::const_iterator position) const;
  ImpairmentSettings changed(const ImpairmentSettings& in_force, const ChangeRequest& request) const;
  void apply(const ChangeRequest& request, const ImpairmentSettings& settings);

  ImpairmentSettings active_;
  std::vector<Scheduled> scheduled_;  // by at_step, equal steps in request order
  std::uint32_t change_count_ = 0;
  std::uint64_t last_request_id_ = 0;
  bool last_request_accepted_ = false;
  std::string last_change_;
  StatusHook hook_;
};

/// The relay for spec's message type. Throws DdsError / std::invalid_argument on set-up errors.
std::unique_ptr<Relay> make_relay(const transport::Participant& participant, const WireConfig& config,
                                  const RelaySpec& spec);

}  // namespace ntvarm::wire
