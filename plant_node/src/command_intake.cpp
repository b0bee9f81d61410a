#include "ntvarm/plant/command_intake.hpp"

#include <spdlog/spdlog.h>

#include <cmath>

#include "ntvarm/node/wall_clock.hpp"

namespace ntvarm::plant {

namespace tp = ntvarm::transport;

namespace {

// Samples taken per call: a step normally brings one command (two with a misbehaving peer); a full batch is
// followed by another take, so nothing is left behind.
constexpr std::size_t kTakeBatch = 8;

}  // namespace

CommandGateConfig CommandIntake::gate_config(const PlantOptions& o) {
  CommandGateConfig c;
  const auto n = static_cast<Eigen::Index>(o.model.dof());
  c.torque_limit = Eigen::VectorXd(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double model_limit = o.model.links[static_cast<std::size_t>(i)].limits.effort;
    c.torque_limit(i) = o.torque_limit.size() == n                      ? o.torque_limit(i)
                        : o.torque_limit.size() == 1                    ? o.torque_limit(0)
                        : std::isfinite(model_limit) && model_limit > 0 ? model_limit
                                                                        : 1e4;
  }
  c.selected_source = o.source;
  return c;
}

CommandIntake::CommandIntake(const PlantOptions& o, const tp::Participant& participant,
                             const std::string& command_topic)
    : robot_id_(o.robot_id),
      source_(o.source),
      node_name_(o.node_name),
      gate_(gate_config(o)),
      rogues_(participant, command_topic, o.source, o.command_relays, o.node_name),
      saturated_(Eigen::VectorXd::Zero(static_cast<Eigen::Index>(o.model.dof()))) {}

CommandIntake::Taken CommandIntake::take(tp::Reader<msg::JointCommand>& reader, std::uint64_t step,
                                         bool exact_step, std::int64_t state_wall_ns, Eigen::VectorXd& tau) {
  Taken taken;
  const auto handle = [&](const msg::JointCommand& c, const tp::SampleInfo& info) {
    if (c.robot_id != robot_id_) return;  // another robot's command (keyed instances share the topic)
    const std::string_view source = tp::to_string_view(c.source);
    if (!rogues_.accept(info.publication_handle, source)) return;
    const Eigen::Map<const Eigen::VectorXd> command_tau = tp::view(c.tau);
    if (exact_step && c.step < step && (source_.empty() || source == source_)) {
      ++late_;  // answers a step we already left (after a timeout)
      return;
    }
    const Verdict v = gate_.check(source, c.step, step, exact_step, command_tau, saturated_);
    if (v != Verdict::accepted) {
      if (rejected_[static_cast<int>(v)]++ == 0 || rejected_[static_cast<int>(v)] % 1000 == 0) {
        spdlog::warn("{}: rejected command for step {} from '{}': {} ({} so far)", node_name_, c.step, source,
                     describe(v), rejected_[static_cast<int>(v)]);
      }
      // The gate judges the source first: any later verdict is about the selected source's own command.
      if (exact_step && c.step == step && v != Verdict::wrong_source && v != Verdict::wrong_step)
        taken.refused_current = true;
      return;
    }
    if (c.source_wall_time_ns > 0 && state_wall_ns > 0 && c.step == step) {
      latencies_us_.add(static_cast<double>(wall_time_ns() - state_wall_ns) * 1e-3);
    }
    if (!exact_step && c.step + 1 < step) ++late_;
    tau = saturated_;
    ++applied_;
    if (source != last_source_) last_source_.assign(source);  // allocates only when the source changes
    taken.accepted = true;
    taken.answers_current = taken.answers_current || c.step == step;
  };
  while (reader.take_each(handle, kTakeBatch) == kTakeBatch) {
  }
  return taken;
}

}  // namespace ntvarm::plant
