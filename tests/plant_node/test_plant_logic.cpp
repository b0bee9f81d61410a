// The plant node's pure pieces: command gate, measurement noise, events, safe hold, the CSV log.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <vector>

#include "ntvarm/dynamics/algorithms.hpp"
#include "ntvarm/model/builtin_robots.hpp"
#include "ntvarm/plant/command_gate.hpp"
#include "ntvarm/plant/measurement_noise.hpp"
#include "ntvarm/plant/plant_config.hpp"
#include "ntvarm/plant/plant_events.hpp"
#include "ntvarm/plant/plant_log.hpp"
#include "ntvarm/plant/safe_hold.hpp"

namespace ntvarm::plant {
namespace {

using Eigen::VectorXd;

CommandGate make_gate(std::string source = "") {
  return CommandGate({VectorXd::Constant(2, 100.0), 10.0, std::move(source)});
}

TEST(CommandGate, AcceptsSaturatesAndRejects) {
  CommandGate gate = make_gate("ctrl");
  VectorXd out;
  EXPECT_EQ(gate.check("ctrl", 3, 3, true, VectorXd::Constant(2, 5.0), out), Verdict::accepted);
  EXPECT_EQ(out, VectorXd::Constant(2, 5.0));
  EXPECT_EQ(gate.check("ctrl", 4, 4, true, (VectorXd(2) << 150.0, -250.0).finished(), out),
            Verdict::accepted);
  EXPECT_EQ(out, (VectorXd(2) << 100.0, -100.0).finished());
  EXPECT_EQ(gate.saturated_count(), 1u);
  EXPECT_EQ(gate.check("ctrl", 5, 5, true, VectorXd::Constant(3, 1.0), out), Verdict::bad_size);
  EXPECT_EQ(gate.check("ctrl", 5, 5, true, VectorXd::Constant(2, NAN), out), Verdict::not_finite);
  EXPECT_EQ(gate.check("ctrl", 5, 5, true, VectorXd::Constant(2, INFINITY), out), Verdict::not_finite);
  EXPECT_EQ(gate.check("ctrl", 5, 5, true, VectorXd::Constant(2, 1001.0), out), Verdict::out_of_limits);
  EXPECT_EQ(gate.check("rogue", 5, 5, true, VectorXd::Zero(2), out), Verdict::wrong_source);
  EXPECT_EQ(gate.check("ctrl", 6, 5, true, VectorXd::Zero(2), out), Verdict::wrong_step);
  // Realtime: older than the last accepted is stale, newer than the plant is impossible.
  EXPECT_EQ(gate.check("ctrl", 3, 9, false, VectorXd::Zero(2), out), Verdict::wrong_step);
  EXPECT_EQ(gate.check("ctrl", 10, 9, false, VectorXd::Zero(2), out), Verdict::wrong_step);
  EXPECT_EQ(gate.check("ctrl", 8, 9, false, VectorXd::Zero(2), out), Verdict::accepted);
}

TEST(CommandGate, RejectsBadConfiguration) {
  EXPECT_THROW(CommandGate({VectorXd::Constant(2, 0.0), 10.0, ""}), std::invalid_argument);
  EXPECT_THROW(CommandGate({VectorXd(), 10.0, ""}), std::invalid_argument);
}

TEST(MeasurementNoise, SeededAndBounded) {
  NoiseConfig c{NoiseDistribution::uniform, 0.1, 0.2, 42};
  MeasurementNoise a(c), b(c), other({NoiseDistribution::uniform, 0.1, 0.2, 43});
  for (int k = 0; k < 1000; ++k) {
    VectorXd qa = VectorXd::Zero(2), va = VectorXd::Zero(2), qb = qa, vb = va, qo = qa, vo = va;
    a.apply(qa, va);
    b.apply(qb, vb);
    other.apply(qo, vo);
    EXPECT_EQ(qa, qb);
    EXPECT_EQ(va, vb);
    EXPECT_LE(qa.cwiseAbs().maxCoeff(), 0.1);
    EXPECT_LE(va.cwiseAbs().maxCoeff(), 0.2);
    if (k == 0) {
      EXPECT_NE(qa, qo);
    }
  }
  EXPECT_THROW(parse_noise_distribution("pink"), std::invalid_argument);
}

TEST(PlantEvents, ReadFromThePlantFileWithErrorsAtTheirLine) {
  const YAML::Node good = YAML::Load(
      "payload_changes:\n  - {time: 3.0, link: 1, mass: 10.0}\n"
      "disturbances:\n  - {start: 1.0, stop: 2.0, amplitude: [1.5, 0.0]}\n"
      "noise: {type: uniform, q: 0.1, qd: 0.1}\nseed: 9\n");
  const PlantNodeConfig c = read_plant_config(good, YamlFields("good.yaml"), 2);
  PlantEvents e;
  e.payload_changes = c.settings.payload_changes;
  e.disturbances = c.settings.disturbances;
  ASSERT_EQ(e.payload_changes.size(), 1u);
  EXPECT_EQ(e.payload_changes[0].mass, 10.0);
  EXPECT_EQ(e.payload_changes[0].link, 1);
  EXPECT_EQ(c.settings.noise.type, "uniform");
  EXPECT_EQ(c.seed, 9u);
  EXPECT_NO_THROW(e.validate(2));
  EXPECT_EQ(e.disturbance(1.5, 2)(0), 1.5);
  EXPECT_EQ(e.disturbance(2.5, 2)(0), 0.0);
  // The in-place form (the plant's per-step path) gives the same sum and overwrites what was there.
  Eigen::VectorXd into = Eigen::VectorXd::Constant(2, 7.0);
  e.disturbance_into(1.5, into);
  EXPECT_EQ(into, e.disturbance(1.5, 2));
  e.disturbance_into(2.5, into);
  EXPECT_EQ(into, Eigen::VectorXd::Zero(2));
  PlantEvents two;  // overlapping: a constant and a sine, tau_d = a1 + a2 sin(2 pi f (t - start2))
  two.disturbances.push_back({0.0, 10.0, 0.0, Eigen::Vector2d(1.0, 2.0)});
  two.disturbances.push_back({1.0, 10.0, 0.25, Eigen::Vector2d(0.0, 4.0)});
  two.disturbance_into(2.0, into);  // sin(2 pi 0.25 * 1) = 1
  EXPECT_NEAR(into(0), 1.0, 1e-15);
  EXPECT_NEAR(into(1), 6.0, 1e-15);

  // What the file writer writes reads back the same.
  const PlantNodeConfig again = read_plant_config(write_plant_config(c), YamlFields("again.yaml"), 2);
  EXPECT_EQ(again.settings.disturbances[0].amplitude, c.settings.disturbances[0].amplitude);
  EXPECT_EQ(again.settings.payload_changes[0].time, 3.0);

  const auto error = [](const std::string& text) {
    try {
      read_plant_config(YAML::Load(text), YamlFields("bad.yaml"), 2);
    } catch (const YamlError& ex) {
      return std::string(ex.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(error("payload_changes:\n  - {time: 3.0, link: 1, mass: 10.0}\nnoize: {}\n")
                .find("bad.yaml:3: noize: unknown key"),
            std::string::npos);
  EXPECT_NE(error("payload_changes:\n  - {time: soon, link: 1, mass: 10.0}\n")
                .find("bad.yaml:2: payload_changes[0].time: 'soon' is not a number"),
            std::string::npos);
  EXPECT_NE(error("payload_changes:\n  - {time: 1, link: 5, mass: 10.0}\n")
                .find("payload_changes[0].link: the robot has links 0..1"),
            std::string::npos);
  EXPECT_NE(
      error("disturbances:\n  - {start: 1, amplitude: [1]}\n").find("disturbances[0].amplitude: expected n"),
      std::string::npos);
  PlantEvents out_of_range;
  out_of_range.payload_changes.push_back({1.0, 5, 1.0});
  EXPECT_THROW(out_of_range.validate(2), std::invalid_argument);
}

TEST(SafeHold, CompensatesGravityAndDamps) {
  const Model model = builtin_robot("thesis2link");
  Data data(model);
  SafeHold hold(model, HoldMode::gravity_damping, 5.0);
  const VectorXd q = (VectorXd(2) << 0.3, -0.4).finished(), qd = (VectorXd(2) << 1.0, -2.0).finished();
  EXPECT_LT((hold.torque(q, qd) - (gravity_torque(model, data, q) - 5.0 * qd)).norm(), 1e-12);
  SafeHold zero(model, HoldMode::zero_torque, 0.0);
  EXPECT_EQ(zero.torque(q, qd), VectorXd::Zero(2));
  EXPECT_THROW(parse_hold_mode("float"), std::invalid_argument);
}

std::string file_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Staged lines (formatted after the next state went out) are the lines written at once, in order, the last
// one included when the log goes; the text is printf's "%.12g" of every value.
TEST(PlantLog, StagedLinesAreTheLinesWrittenAtOnce) {
  const auto dir = std::filesystem::temp_directory_path() / ("plant_log_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string direct = (dir / "direct.csv").string(), staged = (dir / "staged.csv").string();
  std::mt19937 rng(7);
  std::normal_distribution<double> g(0.0, 3.0);
  std::vector<std::vector<VectorXd>> rows;
  for (int i = 0; i < 5; ++i) {
    std::vector<VectorXd> v;
    for (int j = 0; j < 5; ++j) v.push_back((VectorXd(2) << g(rng), g(rng) * 1e-7).finished());
    rows.push_back(v);
  }
  {
    PlantLog a(direct, 2), b(staged, 2);
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const auto& r = rows[i];
      const double t = static_cast<double>(i) * 1e-3;
      a.write(i, t, r[0], r[1], r[2], r[3], r[4], i == 2);
      b.stage(i, t, r[0], r[1], r[2], r[3], r[4], i == 2);
      if (i % 2 == 0) b.write_staged();  // else the next stage writes it first
    }
  }
  const std::string text = file_text(direct);
  EXPECT_EQ(file_text(staged), text);
  std::string expected = "step,t,q1,q2,qd1,qd2,q_true1,q_true2,qd_true1,qd_true2,tau1,tau2,hold\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    char cell[64];
    expected += std::to_string(i);
    std::snprintf(cell, sizeof cell, ",%.12g", static_cast<double>(i) * 1e-3);
    expected += cell;
    for (const VectorXd& v : rows[i]) {
      for (Eigen::Index j = 0; j < v.size(); ++j) {
        std::snprintf(cell, sizeof cell, ",%.12g", v(j));
        expected += cell;
      }
    }
    expected += i == 2 ? ",1\n" : ",0\n";
  }
  EXPECT_EQ(text, expected);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ntvarm::plant
