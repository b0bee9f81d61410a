// A CSV record of the estimates an estimator node published: one line per estimate with its stamp, whether
// it is valid, the fit's rank, residual and condition number, and the estimated parameters.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <fstream>
#include <string>

#include "ntvarm/node/csv_line.hpp"

namespace ntvarm::estimator {

class EstimateLog {
 public:
  /// Writes the header "step,sim_time,valid,rank,residual,condition,zeta1..zeta{parameters}"; throws
  /// std::invalid_argument when the file cannot be created.
  EstimateLog(const std::string& path, Eigen::Index parameters);
  /// Numbers as printf's %.12g writes them (valid as 0 or 1).
  void write(std::uint64_t step, double sim_time, bool valid, std::uint32_t rank, double residual,
             double condition, const Eigen::VectorXd& estimate);

 private:
  std::ofstream out_;
  node::CsvLine line_{12};  // reused: no allocation per line
};

}  // namespace ntvarm::estimator
