#include "ntvarm/estimator/estimate_log.hpp"

#include <stdexcept>

namespace ntvarm::estimator {

EstimateLog::EstimateLog(const std::string& path, Eigen::Index parameters) : out_(path) {
  if (!out_) throw std::invalid_argument("cannot write the estimate log '" + path + "'");
  out_ << "step,sim_time,valid,rank,residual,condition";
  for (Eigen::Index i = 0; i < parameters; ++i) out_ << ",zeta" << i + 1;
  out_ << '\n';
}

void EstimateLog::write(std::uint64_t step, double sim_time, bool valid, std::uint32_t rank, double residual,
                        double condition, const Eigen::VectorXd& estimate) {
  line_.clear();
  line_.cell(step);
  line_.cell(sim_time);
  line_.cell(std::uint64_t{valid ? 1u : 0u});
  line_.cell(std::uint64_t{rank});
  line_.cell(residual);
  line_.cell(condition);
  for (Eigen::Index i = 0; i < estimate.size(); ++i) line_.cell(estimate(i));
  line_.end_line();
  out_.write(line_.text().data(), static_cast<std::streamsize>(line_.text().size()));
}

}  // namespace ntvarm::estimator
