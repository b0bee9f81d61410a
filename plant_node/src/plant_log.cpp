#include "ntvarm/plant/plant_log.hpp"

#include <stdexcept>

namespace ntvarm::plant {

PlantLog::PlantLog(const std::string& path, Eigen::Index dof) {
  if (path.empty()) return;
  file_.open(path);
  if (!file_) throw std::invalid_argument("cannot write the plant log " + path);
  file_ << "step,t";
  for (const char* f : {"q", "qd", "q_true", "qd_true", "tau"}) {
    for (Eigen::Index i = 0; i < dof; ++i) file_ << "," << f << i + 1;
  }
  file_ << ",hold\n";
  for (Eigen::VectorXd* v : {&staged_.q, &staged_.qd, &staged_.q_true, &staged_.qd_true, &staged_.tau})
    v->resize(dof);
}

PlantLog::~PlantLog() { write_staged(); }

void PlantLog::write(std::uint64_t step, double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                     const Eigen::VectorXd& q_true, const Eigen::VectorXd& qd_true,
                     const Eigen::VectorXd& tau, bool hold) {
  if (!enabled()) return;
  line_.clear();
  line_.cell(step);
  line_.cell(t);
  for (const Eigen::VectorXd* v : {&q, &qd, &q_true, &qd_true, &tau}) {
    for (Eigen::Index i = 0; i < v->size(); ++i) line_.cell((*v)(i));
  }
  line_.cell(static_cast<std::uint64_t>(hold ? 1 : 0));
  line_.end_line();
  file_.write(line_.text().data(), static_cast<std::streamsize>(line_.text().size()));
}

void PlantLog::stage(std::uint64_t step, double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                     const Eigen::VectorXd& q_true, const Eigen::VectorXd& qd_true,
                     const Eigen::VectorXd& tau, bool hold) {
  if (!enabled()) return;
  write_staged();
  staged_.step = step;
  staged_.t = t;
  staged_.q = q;  // sized in the constructor: no allocation for the robot's vectors
  staged_.qd = qd;
  staged_.q_true = q_true;
  staged_.qd_true = qd_true;
  staged_.tau = tau;
  staged_.hold = hold;
  has_staged_ = true;
}

void PlantLog::write_staged() {
  if (!has_staged_) return;
  has_staged_ = false;
  write(staged_.step, staged_.t, staged_.q, staged_.qd, staged_.q_true, staged_.qd_true, staged_.tau,
        staged_.hold);
}

}  // namespace ntvarm::plant
