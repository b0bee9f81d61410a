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

// Scheduled changes are kept in step order (equal steps in request order), whatever order they came in, and
// each is a change of the settings in force at its step: a change for an earlier step than one already
// queued comes first, and the later one then applies on top of it.
void Relay::request_change(const ChangeRequest& request) {
  const auto later =
      std::upper_bound(scheduled_.begin(), scheduled_.end(), request.at_step,
                       [](std::uint64_t at, const Scheduled& s) { return at < s.request.at_step; });
  ImpairmentSettings settings;
  try {
    settings = settings_after(request, request.at_step == 0 ? scheduled_.begin() : later);
  } catch (const std::exception& e) {
    last_request_id_ = request.request_id;
    last_request_accepted_ = false;
    last_change_ = std::string("refused: ") + e.what();
    notify();
    return;
  }
  if (request.at_step == 0) {
    apply(request, settings);
    return;
  }
  scheduled_.insert(later, Scheduled{request});
  last_request_id_ = request.request_id;
  last_request_accepted_ = true;
  last_change_ = "scheduled for step " + std::to_string(request.at_step) + ": " + settings.to_text();
  notify();
}

// The settings `request` makes out of those in force just before it: the active ones with every scheduled
// change before `position` applied. Throws what apply_settings and check_applicable throw.
ImpairmentSettings Relay::settings_after(const ChangeRequest& request,
                                         std::vector<Scheduled>::const_iterator position) const {
  ImpairmentSettings in_force = active_;
  for (auto it = scheduled_.cbegin(); it != position; ++it) in_force = changed(in_force, it->request);
  return changed(in_force, request);
}

ImpairmentSettings Relay::changed(const ImpairmentSettings& in_force, const ChangeRequest& request) const {
  ImpairmentSettings settings = request.reset ? ImpairmentSettings{} : in_force;
  apply_settings(settings, request.settings, config_.dt);
  check_applicable(settings, spec_.message_type().kind, spec_.topic);
  return settings;
}

void Relay::apply_due_changes(std::uint64_t step) {
  while (!scheduled_.empty() && scheduled_.front().request.at_step <= step) {
    const ChangeRequest request = std::move(scheduled_.front().request);
    scheduled_.erase(scheduled_.begin());
    try {
      apply(request, changed(active_, request));
    } catch (const std::exception& e) {
      // Checked when requested against the same settings, so not expected; said rather than dropped.
      last_request_id_ = request.request_id;
      last_request_accepted_ = false;
      last_change_ = "refused at step " + std::to_string(request.at_step) + ": " + e.what();
      notify();
    }
  }
}

void Relay::apply(const ChangeRequest& request, const ImpairmentSettings& settings) {
  reconfigure(settings);
  active_ = settings;
  ++change_count_;
  last_request_id_ = request.request_id;
  last_request_accepted_ = true;
  last_change_ =
      (request.at_step ? "from step " + std::to_string(request.at_step) + ": " : "") + active_.to_text();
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
