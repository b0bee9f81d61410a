// The impairment settings' text form and the wire node's configuration (YAML and command-line options).
#include <gtest/gtest.h>

#include <fstream>

#include "ntvarm/wire/impairment_settings.hpp"
#include "ntvarm/wire/wire_config.hpp"

namespace ntvarm::wire {
namespace {

TEST(ImpairmentSettings, ParsesUnitsAndPercentages) {
  ImpairmentSettings s;
  apply_settings(s, "delay=2ms, jitter=500us distribution=normal,loss=5%,duplicate=0.01", 1e-3);
  EXPECT_DOUBLE_EQ(s.delay.delay, 0.002);
  EXPECT_DOUBLE_EQ(s.delay.jitter, 0.0005);
  EXPECT_EQ(s.delay.distribution, Distribution::normal);
  EXPECT_DOUBLE_EQ(s.loss, 0.05);
  EXPECT_DOUBLE_EQ(s.duplicate, 0.01);
  apply_settings(s, "delay=5steps", 2e-4);
  EXPECT_DOUBLE_EQ(s.delay.delay, 0.001);
  apply_settings(s, "delay=0.25s,reorder=0.1,reorder_gap=3ms,rate=100,rate_burst=4", 1e-3);
  EXPECT_DOUBLE_EQ(s.delay.delay, 0.25);
  EXPECT_DOUBLE_EQ(s.reorder.gap, 0.003);
  EXPECT_DOUBLE_EQ(s.rate.rate, 100.0);
  apply_settings(s, "none", 1e-3);
  EXPECT_EQ(s, ImpairmentSettings{});
  EXPECT_FALSE(s.any());
}

TEST(ImpairmentSettings, TextRoundTrips) {
  ImpairmentSettings s;
  apply_settings(s,
                 "delay=2ms,jitter=1ms,distribution=normal,loss=0.05,burst_enter=0.01,burst_exit=0.3,"
                 "burst_loss_good=0.001,burst_loss_bad=0.9,duplicate=0.02,reorder=0.1,reorder_gap=4ms,"
                 "noise_q=0.001,noise_qd=0.01,noise_distribution=normal,rate=200,rate_burst=3",
                 1e-3);
  ImpairmentSettings back;
  apply_settings(back, s.to_text(), 1e-3);
  EXPECT_EQ(back, s);
  EXPECT_EQ(ImpairmentSettings{}.to_text(), "none");
}

TEST(ImpairmentSettings, BadInputIsRefusedNamingTheKeyAndLeavesTheSettings) {
  ImpairmentSettings s;
  apply_settings(s, "loss=0.1", 1e-3);
  const auto refused = [&](const std::string& text, const std::string& needle) {
    try {
      apply_settings(s, text, 1e-3);
      ADD_FAILURE() << text << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
    EXPECT_DOUBLE_EQ(s.loss, 0.1) << text;
  };
  refused("loss=0.5,delay=2 ms", "expected KEY=VALUE");
  refused("loss=0.5,delay=2xs", "delay");
  refused("loss=120%", "loss");
  refused("loss=0.5,jitter=-1ms", "jitter");
  refused("loss=0.5,wobble=1", "unknown impairment 'wobble'");
  refused("loss=0.5,distribution=cauchy", "distribution");
  refused("loss=0.5,burst_enter=0.1,burst_exit=0", "burst_exit");
  refused("loss=nan", "loss");
  refused("loss=0.5,rate_burst=0.5", "rate_burst");
  refused("loss", "expected KEY=VALUE");
}

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(WireConfig, ReadsAFileAndResolvesTheRelays) {
  const std::string path = write_temp("wire_ok.yaml",
                                      "name: w1\n"
                                      "mode: realtime\n"
                                      "dt: 0.002\n"
                                      "seed: 9\n"
                                      "prefix: far/\n"
                                      "relays:\n"
                                      "  - topic: ntvarm/joint_state\n"
                                      "    direction: state\n"
                                      "    impair: {delay: 2steps, jitter: 1ms, loss: 5%, noise_q: 0.001}\n"
                                      "  - topic: ntvarm/joint_command\n"
                                      "    direction: command\n"
                                      "    impair: \"loss=0.02,duplicate=0.01\"\n"
                                      "  - {topic: ntvarm/reference, direction: command}\n");
  WireConfig c = load_wire_config(path);
  c.resolve();
  EXPECT_EQ(c.name, "w1");
  EXPECT_EQ(c.mode, Mode::realtime);
  EXPECT_EQ(c.seed, 9u);
  ASSERT_EQ(c.relays.size(), 3u);
  EXPECT_DOUBLE_EQ(c.relays[0].impairments.delay.delay, 0.004);  // 2 steps of the file's dt
  EXPECT_EQ(c.relays[0].type, "JointState");
  EXPECT_TRUE(c.relays[0].is_required());
  EXPECT_EQ(c.input_topic(c.relays[0]), "ntvarm/joint_state");
  EXPECT_EQ(c.output_topic(c.relays[0]), "far/ntvarm/joint_state");
  EXPECT_EQ(c.input_topic(c.relays[1]), "far/ntvarm/joint_command");
  EXPECT_EQ(c.output_topic(c.relays[1]), "ntvarm/joint_command");
  EXPECT_DOUBLE_EQ(c.relays[1].impairments.duplicate, 0.01);
  EXPECT_EQ(c.relays[2].type, "Reference");
  EXPECT_FALSE(c.relays[2].is_required());
  // The command line's dt replaces the file's before "steps" are converted.
  EXPECT_DOUBLE_EQ(
      load_wire_config(path, [](WireConfig& w) { w.dt = 0.001; }).relays[0].impairments.delay.delay, 0.002);
}

TEST(WireConfig, DefaultsAndCommandLineOptions) {
  WireConfig c;
  apply_impair_option(c, "ntvarm/joint_state:delay=5steps,loss=5%");
  apply_impair_option(c, "ntvarm/joint_command@command:loss=1%");
  add_relay_option(c, "ntvarm/plant_status@state");
  c.resolve();
  ASSERT_EQ(c.relays.size(), 3u);
  EXPECT_DOUBLE_EQ(c.relays[0].impairments.delay.delay, 0.005);
  EXPECT_DOUBLE_EQ(c.relays[1].impairments.loss, 0.01);
  EXPECT_EQ(c.relays[2].type, "PlantStatus");
  WireConfig d;
  d.resolve();
  EXPECT_EQ(d.relays.size(), 2u);
  EXPECT_FALSE(d.relays[0].impairments.any());
}

void expect_error(const std::string& yaml, const std::string& needle) {
  const std::string path = write_temp("wire_bad.yaml", yaml);
  try {
    WireConfig c = load_wire_config(path);
    c.resolve();
    ADD_FAILURE() << "accepted:\n" << yaml;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

TEST(WireConfig, MalformedFilesNameTheFileLineAndKey) {
  expect_error("mode: lockstep\nspeed: 3\n", "wire_bad.yaml:2: speed: unknown key");
  expect_error("mode: sometimes\n", "wire_bad.yaml:1: mode: expected lockstep or realtime, got 'sometimes'");
  expect_error("relays:\n  - topic: ntvarm/joint_state\n    direction: sideways\n",
               "wire_bad.yaml:3: relays[0].direction: expected state or command");
  expect_error(
      "relays:\n  - topic: ntvarm/joint_state\n    direction: state\n    impair: {delay: 2 parsecs}\n",
      "wire_bad.yaml:4: relays[0].impair.delay");
  expect_error("relays:\n  - direction: state\n", "wire_bad.yaml:2: relays[0].topic: missing");
  expect_error("relays:\n  - {topic: my/topic, direction: state}\n", "cannot tell the message type");
  expect_error("relays:\n  - {topic: ntvarm/joint_command, direction: command, impair: {noise_q: 0.1}}\n",
               "JointState only");
  expect_error("relays:\n  - {topic: ntvarm/reference, direction: command, impair: {loss: 0.1}}\n",
               "only JointState and JointCommand relays take impairments");
  expect_error(
      "relays:\n  - {topic: ntvarm/joint_state, direction: state}\n  - {topic: ntvarm/joint_state, "
      "direction: state}\n",
      "given twice");
  expect_error("dt: -1\n", "dt");
  expect_error("relays: [\n", "wire_bad.yaml");
}

TEST(WireConfig, OptionErrors) {
  WireConfig c;
  EXPECT_THROW(apply_impair_option(c, "ntvarm/reference:loss=1%"), std::invalid_argument);
  EXPECT_THROW(apply_impair_option(c, "nocolon"), std::invalid_argument);
  EXPECT_THROW(add_relay_option(c, "ntvarm/joint_state"), std::invalid_argument);
  EXPECT_THROW(add_relay_option(c, "ntvarm/joint_state@up"), std::invalid_argument);
  add_relay_option(c, "ntvarm/joint_state@command");
  EXPECT_THROW(apply_impair_option(c, "ntvarm/joint_state:loss=1%"),
               std::invalid_argument);  // both directions
}

}  // namespace
}  // namespace ntvarm::wire
