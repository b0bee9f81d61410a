// The estimate log writes each number as printf's %.12g does, which is also what the ostream of precision
// 12 it replaced wrote: both are the oracles here, on values where the formats could part (signed zero,
// subnormals, the switch to exponent notation, 12 significant digits rounding up, inf, nan, the widest
// integers).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "ntvarm/estimator/estimate_log.hpp"

namespace ntvarm::estimator {
namespace {

struct Line {
  std::uint64_t step;
  double sim_time;
  bool valid;
  std::uint32_t rank;
  double residual, condition;
  std::vector<double> estimate;
};

std::string printf_line(const Line& l) {
  char buf[64];
  std::string out;
  std::snprintf(buf, sizeof buf, "%llu,%.12g,%d,%u,%.12g,%.12g", static_cast<unsigned long long>(l.step),
                l.sim_time, l.valid ? 1 : 0, l.rank, l.residual, l.condition);
  out = buf;
  for (const double v : l.estimate) {
    std::snprintf(buf, sizeof buf, ",%.12g", v);
    out += buf;
  }
  return out + "\n";
}

// The estimator node's former formatting, verbatim.
std::string ostream_line(const Line& l) {
  std::ostringstream log;
  log.precision(12);
  log << l.step << ',' << l.sim_time << ',' << (l.valid ? 1 : 0) << ',' << l.rank << ',' << l.residual << ','
      << l.condition;
  for (const double v : l.estimate) log << ',' << v;
  log << '\n';
  return log.str();
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(EstimateLog, LinesAreWhatPrintfAndTheFormerOstreamWrite) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> tricky{0.0,
                                   -0.0,
                                   1.0 / 3.0,
                                   -2.0 / 3.0,
                                   0.999999999999951,  // rounds up to 1 at 12 digits
                                   9.999999999995e-5,  // rounds up across the exponent switch
                                   1e-5,
                                   0.0001,
                                   123456789012.0,  // 12 digits: still fixed notation
                                   1234567890123.0,
                                   1e21,
                                   5e-324,  // subnormal
                                   std::numeric_limits<double>::min(),
                                   std::numeric_limits<double>::max(),
                                   -inf,
                                   nan,
                                   -nan,
                                   2.5,
                                   3.0e8};
  const std::vector<Line> lines{
      {0, 0.0, false, 0, nan, inf, {0.0, 0.0, 0.0, 0.0}},
      {10, 0.01, true, 4, 1.234567890123456e-7, 12345.678901234, {0.1, 5.000000000004, 2.5, -1e-17}},
      {std::numeric_limits<std::uint64_t>::max(), 1e300, true, std::numeric_limits<std::uint32_t>::max(),
       -0.0, 5e-324, tricky},
  };
  const std::string path =
      (std::filesystem::temp_directory_path() / ("ntvarm_estimate_log_" + std::to_string(getpid()) + ".csv"))
          .string();
  {
    EstimateLog log(path, 4);
    for (const Line& l : lines) {
      log.write(
          l.step, l.sim_time, l.valid, l.rank, l.residual, l.condition,
          Eigen::Map<const Eigen::VectorXd>(l.estimate.data(), static_cast<Eigen::Index>(l.estimate.size())));
    }
  }
  std::string expected = "step,sim_time,valid,rank,residual,condition,zeta1,zeta2,zeta3,zeta4\n";
  for (const Line& l : lines) {
    EXPECT_EQ(printf_line(l), ostream_line(l));  // the two oracles agree
    expected += printf_line(l);
  }
  EXPECT_EQ(read_file(path), expected);
  std::remove(path.c_str());
}

TEST(EstimateLog, AFileThatCannotBeCreatedIsRefused) {
  EXPECT_THROW(EstimateLog("/nonexistent_dir/estimates.csv", 4), std::invalid_argument);
}

}  // namespace
}  // namespace ntvarm::estimator
