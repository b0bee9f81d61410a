#include "ntvarm/controller/command_log.hpp"

#include <stdexcept>

namespace ntvarm::controller {

CommandLog::CommandLog(const std::string& path, std::size_t dof) : out_(path), dof_(dof) {
  if (!out_) throw std::runtime_error("cannot create the command log '" + path + "'");
  out_ << "step,sim_time,controller,flags";
  for (std::size_t i = 0; i < dof; ++i) out_ << ",tau" << i;
  for (std::size_t i = 0; i < dof; ++i) out_ << ",q" << i;
  out_ << "\n";
}

void CommandLog::write(std::uint64_t step, double sim_time, const std::string& controller,
                       std::uint32_t flags, const Eigen::VectorXd& tau,
                       const Eigen::Ref<const Eigen::VectorXd>& q) {
  line_.clear();
  line_.cell(step);
  line_.cell(sim_time);
  line_.cell(controller);
  line_.cell(std::uint64_t{flags});
  for (Eigen::Index i = 0; i < tau.size(); ++i) line_.cell(tau(i));
  // A state of the wrong size leaves its fields empty, so every line has the same columns.
  const bool q_fits = q.size() == static_cast<Eigen::Index>(dof_);
  for (std::size_t i = 0; i < dof_; ++i) {
    if (q_fits) {
      line_.cell(q(static_cast<Eigen::Index>(i)));
    } else {
      line_.empty_cell();
    }
  }
  line_.end_line();
  out_.write(line_.text().data(), static_cast<std::streamsize>(line_.text().size()));
}

}  // namespace ntvarm::controller
