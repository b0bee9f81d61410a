#include "ntvarm/wire/relay.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace ntvarm::wire {

Relay::Relay(const WireConfig& config, const RelaySpec& spec)
    : config_(config),
      spec_(spec),
      input_topic_(config.input_topic(spec)),
      output_topic_(config.output_topic(spec)),
      active_(spec.impairments) {
  last_change_ = "initial: " + active_.to_text();
}

RelayStatus Relay::status() const {
  RelayStatus s;
  s.newest_step = newest_step_;
  s.counters = counters_;
  s.active = active_;
  s.change_count = change_count_;
  s.last_request_id = last_request_id_;
  s.last_request_accepted = last_request_accepted_;
  s.last_change = last_change_;
  // Figures over the samples that left within kLateReleaseUs; the others are listed (late_releases).
  if (lateness_us_.count() > 0) {
    s.lateness = {lateness_us_.count(),         lateness_us_.mean(),           lateness_us_.stddev(),
                  lateness_us_.percentile(0.5), lateness_us_.percentile(0.99), longest_lateness_us_};
  }
  s.late_releases = late_releases_;
  return s;
}

void Relay::note_lateness(std::uint64_t step, double late_us) {
  longest_lateness_us_ = std::max(longest_lateness_us_, late_us);
  if (late_us <= RelayStatus::kLateReleaseUs) lateness_us_.add(late_us);
  if (late_us > RelayStatus::kLateReleaseUs && late_releases_.size() < RelayStatus::kMaxLateReleases) {
    if (late_releases_.size() < 3) {
      spdlog::warn("{}: {} of step {} left {:.1f} ms late (the machine did not run the wire or its sender)",
                   config_.name, output_topic_, step, late_us * 1e-3);
    }
    late_releases_.push_back({step, late_us});
  }
}

void Relay::request_change(const ChangeRequest& request) {
  Scheduled change{request, {}};
  try {
    change.settings = request.reset        ? ImpairmentSettings{}
                      : scheduled_.empty() ? active_
                                           : scheduled_.back().settings;
    apply_settings(change.settings, request.settings, config_.dt);
    check_applicable(change.settings, spec_.message_type().kind, spec_.topic);
  } catch (const std::exception& e) {
    last_request_id_ = request.request_id;
    last_request_accepted_ = false;
    last_change_ = std::string("refused: ") + e.what();
    notify();
    return;
  }
  if (request.at_step == 0) {
    apply(change);
    return;
  }
  scheduled_.push_back(std::move(change));
  last_request_id_ = request.request_id;
  last_request_accepted_ = true;
  last_change_ =
      "scheduled for step " + std::to_string(request.at_step) + ": " + scheduled_.back().settings.to_text();
  notify();
}

void Relay::apply_due_changes(std::uint64_t step) {
  while (!scheduled_.empty() && scheduled_.front().request.at_step <= step) {
    const Scheduled change = std::move(scheduled_.front());
    scheduled_.erase(scheduled_.begin());
    apply(change);
  }
}

void Relay::apply(const Scheduled& change) {
  reconfigure(change.settings);
  active_ = change.settings;
  ++change_count_;
  last_request_id_ = change.request.request_id;
  last_request_accepted_ = true;
  last_change_ =
      (change.request.at_step ? "from step " + std::to_string(change.request.at_step) + ": " : "") +
      active_.to_text();
  notify();
}

void Relay::input_done(std::uint64_t step) {
  newest_step_ = std::max(newest_step_, step);
  if (config_.mode == Mode::lockstep && config_.status_every > 0 &&
      counters_.received % config_.status_every == 0) {
    notify();
  }
}

}  // namespace ntvarm::wire
