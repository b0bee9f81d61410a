#include "ntvarm/controller/command_log.hpp"

#include <stdexcept>

namespace ntvarm::controller {

CommandLog::CommandLog(const std::string& path, std::size_t dof) : out_(path), dof_(dof) {
  if (!out_) throw std::runtime_error("cannot create the command log '" + path + "'");
  out_.precision(17);
  out_ << "step,sim_time,controller,flags";
  for (std::size_t i = 0; i < dof; ++i) out_ << ",tau" << i;
  for (std::size_t i = 0; i < dof; ++i) out_ << ",q" << i;
  out_ << "\n";
}

void CommandLog::write(std::uint64_t step, double sim_time, const std::string& controller,
                       std::uint32_t flags, const Eigen::VectorXd& tau, const Eigen::VectorXd& q) {
  out_ << step << "," << sim_time << "," << controller << "," << flags;
  for (Eigen::Index i = 0; i < tau.size(); ++i) out_ << "," << tau(i);
  // A state of the wrong size leaves its fields empty, so every line has the same columns.
  const bool q_fits = q.size() == static_cast<Eigen::Index>(dof_);
  for (std::size_t i = 0; i < dof_; ++i) {
    out_ << ",";
    if (q_fits) out_ << q(static_cast<Eigen::Index>(i));
  }
  out_ << "\n";
}

}  // namespace ntvarm::controller
