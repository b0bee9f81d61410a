// The plant's CSV log (PlantOptions::log_path): one line per step with the state published that step
// (measured), the truth, the applied torque and the hold flag. The per-step path allocates nothing.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <fstream>
#include <string>

#include "ntvarm/plant/csv_line.hpp"

namespace ntvarm::plant {

class PlantLog {
 public:
  /// Empty path: no log (write does nothing). Throws std::invalid_argument when the file cannot be written.
  PlantLog(const std::string& path, Eigen::Index dof);

  bool enabled() const { return file_.is_open(); }
  /// step, t, q, qd (measured), q_true, qd_true, tau, hold.
  void write(std::uint64_t step, double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
             const Eigen::VectorXd& q_true, const Eigen::VectorXd& qd_true, const Eigen::VectorXd& tau,
             bool hold);

 private:
  std::ofstream file_;
  CsvLine line_;
};

}  // namespace ntvarm::plant
