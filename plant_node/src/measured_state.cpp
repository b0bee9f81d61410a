#include "ntvarm/plant/measured_state.hpp"

#include "ntvarm/node/wall_clock.hpp"

namespace ntvarm::plant {

namespace tp = ntvarm::transport;

MeasuredState::MeasuredState(std::uint32_t robot_id, Eigen::Index dof, NoiseConfig noise)
    : robot_id_(robot_id), noise_(noise), q_(Eigen::VectorXd::Zero(dof)), qd_(Eigen::VectorXd::Zero(dof)) {
  for (auto* seq : {&msg_->q, &msg_->qd, &msg_->q_true, &msg_->qd_true}) tp::assign_joints(*seq, q_, "state");
}

void MeasuredState::prepare(const sim::JointState& truth, std::uint64_t step, double sim_time,
                            bool hold_active) {
  q_ = truth.q;
  qd_ = truth.qd;
  noise_.apply(q_, qd_);
  msg::JointState& s = *msg_;
  s.robot_id = robot_id_;
  s.step = step;
  s.sim_time = sim_time;
  s.source_wall_time_ns = ntvarm::wall_time_ns();
  // Same lengths every step: assign_joints reuses the buffers (and still refuses a non-finite state).
  tp::assign_joints(s.q, q_, "q");
  tp::assign_joints(s.qd, qd_, "qd");
  tp::assign_joints(s.q_true, truth.q, "q_true");
  tp::assign_joints(s.qd_true, truth.qd, "qd_true");
  s.flags =
      (noise_.active() ? ntvarm_msg_STATE_NOISY : 0u) | (hold_active ? ntvarm_msg_STATE_HOLD_ACTIVE : 0u);
  wall_ns_ = s.source_wall_time_ns;
}

}  // namespace ntvarm::plant
