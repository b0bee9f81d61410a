#include "ntvarm/launch/run_metrics.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace ntvarm::launch {
namespace {

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  for (std::string cell; std::getline(s, cell, ',');) out.push_back(cell);
  return out;
}

}  // namespace

TrackingMetrics tracking_metrics(const std::string& path, const Trajectory& reference, double transient) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the plant log");
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ": empty plant log");
  const std::vector<std::string> header = split(line);
  const auto column = [&](const std::string& name) {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == name) return i;
    }
    throw std::runtime_error(path + ": no column " + name);
  };
  const std::size_t n = reference.dof();
  const std::size_t t_col = column("t"), hold_col = column("hold"), step_col = column("step");
  std::vector<std::size_t> q_col(n), tau_col(n);
  for (std::size_t j = 0; j < n; ++j) {
    q_col[j] = column("q_true" + std::to_string(j + 1));
    tau_col[j] = column("tau" + std::to_string(j + 1));
  }
  TrackingMetrics m;
  m.transient = transient;
  m.max_abs_error.assign(n, 0.0);
  m.max_abs_error_whole_run.assign(n, 0.0);
  m.rms_error.assign(n, 0.0);
  m.torque_rms.assign(n, 0.0);
  m.max_abs_torque.assign(n, 0.0);
  std::size_t after = 0;
  for (std::size_t row = 2; std::getline(in, line); ++row) {
    if (line.empty()) continue;
    const std::vector<std::string> cells = split(line);
    if (cells.size() != header.size()) {
      throw std::runtime_error(path + ":" + std::to_string(row) + ": " + std::to_string(cells.size()) +
                               " cells, the header has " + std::to_string(header.size()));
    }
    const auto value = [&](std::size_t c) {
      try {
        return std::stod(cells[c]);
      } catch (const std::exception&) {
        throw std::runtime_error(path + ":" + std::to_string(row) + ": '" + cells[c] + "' is not a number");
      }
    };
    const double t = value(t_col);
    m.steps.push_back(static_cast<std::uint64_t>(value(step_col)));
    m.times.push_back(t);
    const TrajectoryPoint ref = reference.at(t);
    ++m.samples;
    m.final_time = t;
    if (value(hold_col) != 0.0) ++m.hold_steps;
    for (std::size_t j = 0; j < n; ++j) {
      const double q = value(q_col[j]), tau = value(tau_col[j]);
      if (!std::isfinite(q) || !std::isfinite(tau)) m.finite = false;
      m.torque_rms[j] += tau * tau;
      m.max_abs_torque[j] = std::max(m.max_abs_torque[j], std::abs(tau));
      const double e = ref.q(static_cast<Eigen::Index>(j)) - q;
      m.max_abs_error_whole_run[j] = std::max(m.max_abs_error_whole_run[j], std::abs(e));
      if (t >= transient) {
        // std::max drops a NaN: a non-finite error (a NaN reference) makes the maximum infinite instead.
        m.max_abs_error[j] = std::isfinite(e) ? std::max(m.max_abs_error[j], std::abs(e))
                                              : std::numeric_limits<double>::infinity();
        m.rms_error[j] += e * e;
      }
    }
    if (t >= transient) ++after;
  }
  if (m.samples == 0) throw std::runtime_error(path + ": the plant log has no rows");
  for (std::size_t j = 0; j < n; ++j) {
    m.torque_rms[j] = std::sqrt(m.torque_rms[j] / static_cast<double>(m.samples));
    m.rms_error[j] = after > 0 ? std::sqrt(m.rms_error[j] / static_cast<double>(after)) : 0.0;
    if (!m.finite)
      m.max_abs_error[j] = m.max_abs_error_whole_run[j] = std::numeric_limits<double>::infinity();
  }
  return m;
}

void write_reference_csv(const TrackingMetrics& m, const Trajectory& reference, const std::string& path) {
  std::ofstream out(path);
  const std::size_t n = reference.dof();
  out << "step,t";
  for (std::size_t j = 0; j < n; ++j) out << ",q_d" << j + 1;
  for (std::size_t j = 0; j < n; ++j) out << ",qd_d" << j + 1;
  out << '\n';
  out.precision(12);
  for (std::size_t i = 0; i < m.times.size(); ++i) {
    const TrajectoryPoint p = reference.at(m.times[i]);
    out << m.steps[i] << ',' << m.times[i];
    for (Eigen::Index j = 0; j < p.q.size(); ++j) out << ',' << p.q(j);
    for (Eigen::Index j = 0; j < p.qd.size(); ++j) out << ',' << p.qd(j);
    out << '\n';
  }
  if (!out) throw std::runtime_error("cannot write " + path);
}

}  // namespace ntvarm::launch
