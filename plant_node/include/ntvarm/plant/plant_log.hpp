// The plant's CSV log (PlantOptions::log_path): one line per step with the state published that step
// (measured), the truth, the applied torque and the hold flag. The per-step path allocates nothing.
// A step's line can be staged (its values copied) and formatted later, so that the plant writes the next
// state first and the formatting stays off the loop's path; the text is the same either way.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <fstream>
#include <string>

#include "ntvarm/node/csv_line.hpp"

namespace ntvarm::plant {

class PlantLog {
 public:
  /// Empty path: no log (write does nothing). Throws std::invalid_argument when the file cannot be written.
  PlantLog(const std::string& path, Eigen::Index dof);
  PlantLog(const PlantLog&) = delete;
  PlantLog& operator=(const PlantLog&) = delete;
  ~PlantLog();

  bool enabled() const { return file_.is_open(); }
  /// step, t, q, qd (measured), q_true, qd_true, tau, hold.
  void write(std::uint64_t step, double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
             const Eigen::VectorXd& q_true, const Eigen::VectorXd& qd_true, const Eigen::VectorXd& tau,
             bool hold);
  /// The same line, its values kept until write_staged (or the next stage, or the end): lines stay in order.
  void stage(std::uint64_t step, double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
             const Eigen::VectorXd& q_true, const Eigen::VectorXd& qd_true, const Eigen::VectorXd& tau,
             bool hold);
  void write_staged();

 private:
  struct Staged {
    std::uint64_t step = 0;
    double t = 0.0;
    Eigen::VectorXd q, qd, q_true, qd_true, tau;
    bool hold = false;
  };
  std::ofstream file_;
  node::CsvLine line_{12};  // printf "%.12g", as plant.csv always had
  Staged staged_;
  bool has_staged_ = false;
};

}  // namespace ntvarm::plant
