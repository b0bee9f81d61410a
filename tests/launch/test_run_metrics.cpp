// Tracking metrics from a plant log against a known reference, with values computed by hand.

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "ntvarm/launch/run_metrics.hpp"
#include "ntvarm/trajectory/joint_profiles.hpp"

namespace ntvarm::launch {
namespace {

// One joint held at 0 by the reference; the log's q_true = 0.1 t, tau = 2 on even rows and -2 on odd rows.
std::string write_log(const std::string& path, int rows, bool with_nan = false) {
  std::ofstream out(path);
  out << "step,t,q1,qd1,q_true1,qd_true1,tau1,hold\n";
  for (int k = 0; k < rows; ++k) {
    const double t = 0.5 * k;
    const double q = with_nan && k == rows - 1 ? NAN : 0.1 * t;
    out << k << ',' << t << ',' << q << ",0," << q << ",0," << (k % 2 == 0 ? 2 : -2) << ',' << (k == 1 ? 1 : 0)
        << '\n';
  }
  return path;
}

TEST(RunMetrics, MaxRmsAndTorqueAfterTheTransient) {
  const JointwiseTrajectory hold(JointProfile{HoldProfile{0.0}}, 1);
  // t = 0, 0.5, ..., 2.0; transient 1.0 keeps t = 1.0, 1.5, 2.0: errors 0.1, 0.15, 0.2.
  const TrackingMetrics m = tracking_metrics(write_log("metrics_log.csv", 5), hold, 1.0);
  EXPECT_EQ(m.samples, 5u);
  EXPECT_NEAR(m.max_abs_error[0], 0.2, 1e-15);
  EXPECT_NEAR(m.rms_error[0], std::sqrt((0.01 + 0.0225 + 0.04) / 3.0), 1e-15);
  EXPECT_NEAR(m.torque_rms[0], 2.0, 1e-15);
  EXPECT_NEAR(m.max_abs_torque[0], 2.0, 1e-15);
  EXPECT_EQ(m.hold_steps, 1u);
  EXPECT_TRUE(m.finite);
}

TEST(RunMetrics, DivergedRunIsNotFinite) {
  const JointwiseTrajectory hold(JointProfile{HoldProfile{0.0}}, 1);
  const TrackingMetrics m = tracking_metrics(write_log("metrics_nan.csv", 5, true), hold, 0.0);
  EXPECT_FALSE(m.finite);
  EXPECT_TRUE(std::isinf(m.max_abs_error[0]));
}

TEST(RunMetrics, MalformedLogsAreErrorsNamingTheFile) {
  const JointwiseTrajectory two(JointProfile{HoldProfile{0.0}}, 2);
  EXPECT_THROW((void)tracking_metrics(write_log("metrics_one.csv", 3), two, 0.0), std::runtime_error);
  EXPECT_THROW((void)tracking_metrics("no_such_log.csv", two, 0.0), std::runtime_error);
  std::ofstream("metrics_bad.csv") << "step,t,q_true1,tau1,hold\n0,0,x,1,0\n";
  const JointwiseTrajectory one(JointProfile{HoldProfile{0.0}}, 1);
  try {
    (void)tracking_metrics("metrics_bad.csv", one, 0.0);
    ADD_FAILURE();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("metrics_bad.csv:2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ntvarm::launch
