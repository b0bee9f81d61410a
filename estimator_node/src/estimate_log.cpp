#include "ntvarm/estimator/estimate_log.hpp"

#include <charconv>
#include <stdexcept>
#include <type_traits>

namespace ntvarm::estimator {

EstimateLog::EstimateLog(const std::string& path, Eigen::Index parameters) : out_(path) {
  if (!out_) throw std::invalid_argument("cannot write the estimate log '" + path + "'");
  out_ << "step,sim_time,valid,rank,residual,condition";
  for (Eigen::Index i = 0; i < parameters; ++i) out_ << ",zeta" << i + 1;
  out_ << '\n';
}

// to_chars with a precision is printf's %.12g (what an ostream of precision 12 writes), without the
// stream's locale-aware formatting per number.
void EstimateLog::write(std::uint64_t step, double sim_time, bool valid, std::uint32_t rank, double residual,
                        double condition, const Eigen::VectorXd& estimate) {
  line_.clear();
  const auto number = [&](auto v) {
    char buf[32];
    std::to_chars_result r{};
    if constexpr (std::is_floating_point_v<decltype(v)>) {
      r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::general, 12);
    } else {
      r = std::to_chars(buf, buf + sizeof buf, v);
    }
    line_.append(buf, r.ptr);
  };
  number(step);
  line_ += ',';
  number(sim_time);
  line_ += valid ? ",1," : ",0,";
  number(rank);
  line_ += ',';
  number(residual);
  line_ += ',';
  number(condition);
  for (Eigen::Index i = 0; i < estimate.size(); ++i) {
    line_ += ',';
    number(estimate(i));
  }
  line_ += '\n';
  out_.write(line_.data(), static_cast<std::streamsize>(line_.size()));
}

}  // namespace ntvarm::estimator
