#include "ntvarm/plant/event_schedule.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <exception>

#include "ntvarm/transport/sequence.hpp"

namespace ntvarm::plant {

namespace tp = ntvarm::transport;

namespace {

void sort_by_time(std::vector<PayloadChange>& changes) {
  std::sort(changes.begin(), changes.end(),
            [](const PayloadChange& a, const PayloadChange& b) { return a.time < b.time; });
}

}  // namespace

EventSchedule::EventSchedule(const PlantEvents& events, std::size_t dof, std::string node_name)
    : events_(events),
      dof_(dof),
      node_name_(std::move(node_name)),
      pending_payloads_(events.payload_changes) {
  events.validate(dof);
  sort_by_time(pending_payloads_);
}

void EventSchedule::receive(const msg::PlantEvent& e, MeasurementNoise& noise) {
  const Eigen::Map<const Eigen::VectorXd> values = tp::view(e.values);
  try {
    if (e.kind == ntvarm_msg_PAYLOAD_CHANGE && values.size() >= 1) {
      pending_payloads_.push_back({e.at_time, static_cast<int>(e.link_index), values(0)});
      PlantEvents check;
      check.payload_changes = {pending_payloads_.back()};
      check.validate(dof_);
      sort_by_time(pending_payloads_);
    } else if (e.kind == ntvarm_msg_DISTURBANCE_ON) {
      Disturbance d;
      d.start = e.at_time;
      d.amplitude = values;
      PlantEvents check;
      check.disturbances = {d};
      check.validate(dof_);
      runtime_disturbances_.push_back(d);
    } else if (e.kind == ntvarm_msg_DISTURBANCE_OFF) {
      for (auto& d : runtime_disturbances_) d.stop = std::min(d.stop, e.at_time);
    } else if (e.kind == ntvarm_msg_NOISE_CHANGE && values.size() >= 3) {
      NoiseConfig c = events_.noise;
      c.distribution = values(0) == 0   ? NoiseDistribution::none
                       : values(0) == 1 ? NoiseDistribution::uniform
                                        : NoiseDistribution::gaussian;
      c.position = values(1);
      c.velocity = values(2);
      noise.reconfigure(c);
    } else {
      spdlog::warn("{}: ignored plant event {} (kind {}, {} values)", node_name_, e.event_id,
                   static_cast<int>(e.kind), values.size());
    }
  } catch (const std::exception& ex) {
    if (e.kind == ntvarm_msg_PAYLOAD_CHANGE) pending_payloads_.pop_back();
    spdlog::warn("{}: rejected plant event {}: {}", node_name_, e.event_id, ex.what());
  }
}

void EventSchedule::apply_due(double t, double dt, sim::BulletArm& arm) {
  while (!pending_payloads_.empty() && pending_payloads_.front().time <= t + 0.5 * dt) {
    const PayloadChange p = pending_payloads_.front();
    pending_payloads_.erase(pending_payloads_.begin());
    arm.set_link_mass(static_cast<std::size_t>(p.link), p.mass);
    spdlog::info("{}: t = {:.3f} s: link {} mass -> {} kg", node_name_, t, p.link, p.mass);
  }
}

void EventSchedule::applied_torque(double t, const Eigen::VectorXd& tau, Eigen::VectorXd& scratch,
                                   Eigen::VectorXd& applied) const {
  events_.disturbance_into(t, scratch);
  applied.noalias() = tau + scratch;
  for (const Disturbance& d : runtime_disturbances_) {
    if (t >= d.start && t < d.stop) applied += d.amplitude;
  }
}

}  // namespace ntvarm::plant
