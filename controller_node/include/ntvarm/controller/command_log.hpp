// A CSV record of the commands a controller node sent: one line per step with the controller that produced
// it and the measured position it answered, so a switch can be checked step by step.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <fstream>
#include <string>

#include "ntvarm/node/csv_line.hpp"

namespace ntvarm::controller {

class CommandLog {
 public:
  /// Writes the header "step,sim_time,controller,flags,tau0..tau{n-1},q0..q{n-1}"; throws
  /// std::runtime_error when the file cannot be created.
  CommandLog(const std::string& path, std::size_t dof);
  /// `q`: the state's positions where they lie (no copy per line).
  void write(std::uint64_t step, double sim_time, const std::string& controller, std::uint32_t flags,
             const Eigen::VectorXd& tau, const Eigen::Ref<const Eigen::VectorXd>& q);

 private:
  std::ofstream out_;
  std::size_t dof_;
  node::CsvLine line_{17};  // %.17g: every double read back exactly
};

}  // namespace ntvarm::controller
