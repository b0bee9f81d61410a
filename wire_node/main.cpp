// wire_node: an impairing relay between the plant side and the nodes behind it. See
// ntvarm/wire/wire_node.hpp, ntvarm/wire/wire_config.hpp (YAML) and ntvarm/wire/impairment_settings.hpp (the
// impairment keys).
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "ntvarm/node/common_node_options.hpp"
#include "ntvarm/node/config_options.hpp"
#include "ntvarm/node/node_logging.hpp"
#include "ntvarm/node/restart_paths.hpp"
#include "ntvarm/wire/wire_node.hpp"

namespace {

constexpr const char* kFooter = R"(
Topics: a relay of direction `state` reads TOPIC and writes PREFIX+TOPIC (plant -> the nodes behind the
wire); `command` reads PREFIX+TOPIC and writes TOPIC. Start the nodes behind the wire with
  --remap ntvarm/joint_state=wire/ntvarm/joint_state --remap ntvarm/joint_command=wire/ntvarm/joint_command
Default relays: ntvarm/joint_state@state and ntvarm/joint_command@command, unimpaired. Other ntvarm types
may be relayed (--relay TOPIC@DIRECTION[:TYPE]) and are passed on unimpaired. Configuration keys:
`ntv describe node wire`.

Impairment settings (SETTINGS = key=value[,key=value...]; durations 0.002, 2ms, 500us, 5steps (x --dt);
probabilities 0.05 or 5%):
  delay, jitter          added delay max(0, delay + draw); draw uniform on [-jitter, jitter] or normal (std jitter)
  distribution           uniform | normal (the jitter's)
  loss                   independent loss probability
  burst_enter, burst_exit          Gilbert-Elliott burst loss: P(good->bad), P(bad->good) per sample
  burst_loss_good, burst_loss_bad  loss probability in each state (default 0 and 1)
  duplicate              probability that a sample is delivered twice
  reorder, reorder_gap   probability that a sample is held back by reorder_gap more (default 2ms)
  noise_q, noise_qd      JointState only: additive noise on q [rad], qd [rad/s] (q_true, qd_true untouched;
                         flag STATE_NOISY)
  noise_distribution     uniform (+-a) | normal (std a)
  rate, rate_burst       token bucket: rate samples/s, depth rate_burst (default 1); 0 = unlimited
  none                   no impairment

Modes:
  realtime   delays in wall-clock time: each sample is released at its send time (DDS source timestamp)
             + its drawn delay, from a timer queue, so the hop into the wire is part of the delay; loss,
             duplication and reordering act on the real samples. The wire's writers keep the last 64
             samples (a slow reader loses the oldest instead of stalling the link). --realtime-priority runs
             the node at SCHED_FIFO; the summary reports how late releases left (release_lateness_us) and lists
             those more than 20 ms late (late_releases: the machine did not run the wire or the sender).
  lockstep   the plant waits for the command of step k, so nothing can be held back in time. Each input j
             gets an arrival step j + round(delay_j / dt) unless lost; on the input of step k the wire
             writes, stamped with step k, the sample that arrived last by step k (flag DELAYED when older
             than k), or, when none arrived at k, the last delivered content again (STATE_STALE /
             COMMAND_STALE: a zero-order hold), or before anything arrived, the first input's content
             (STATE_INITIAL / COMMAND_INITIAL). A delay of d steps gives the content of step k-d at step k.
             Exactly one output per step; the same seed gives the same run.

Run-time changes: WireControl messages, or `ntv wire set`. Status: WireStatus on ntvarm/wire_status
(`ntv wire show`). Ends at --duration, when the plant reports FINISHED, or on SIGINT/SIGTERM; prints the
summary JSON (counts per relay) on stdout.)";

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "wire_node: relays topics between the plant side and the nodes behind the wire, with seeded "
      "impairments (delay/jitter, loss, burst loss, duplication, reordering, noise, rate limit)"};
  app.footer(kFooter);
  std::vector<std::string> relay_options, impair_options, state_settings, command_settings;
  bool check_only = false;
  ntvarm::wire::WireNodeOptions o;
  ntvarm::ConfigFileOptions file;
  ntvarm::add_config_file_options(app, file, "wire");
  ntvarm::CommonNodeOptions common;  // no --remap: the wire's topics are its configuration's
  common.name_help = "node name (default wire)";
  ntvarm::add_identity_options(app, common);
  ntvarm::add_bus_options(app, common);
  ntvarm::add_log_level_option(app, common);
  const ntvarm::ConfigOptions flags(app, o.config);
  app.add_option("--relay", relay_options, "TOPIC@DIRECTION[:TYPE]: relay another topic (repeatable)");
  app.add_option("--impair", impair_options, "TOPIC[@DIRECTION]:SETTINGS: impair a relay (repeatable)");
  app.add_option("--state", state_settings, "SETTINGS for ntvarm/joint_state@state (= --impair ...)");
  app.add_option("--command", command_settings, "SETTINGS for ntvarm/joint_command@command");
  app.add_flag("--check", check_only, "validate the configuration, print it resolved (JSON) and exit");
  CLI11_PARSE(app, argc, argv);

  try {
    namespace w = ntvarm::wire;
    w::WireConfig& c = o.config;
    const auto options = [&](w::WireConfig& config) { flags.apply(config); };
    if (!file.path.empty()) {
      c = w::load_wire_config(file.path, options);
    } else {
      options(c);
    }
    if (!common.name.empty()) c.name = common.name;
    for (const auto& r : relay_options) w::add_relay_option(c, r);
    for (const auto& s : state_settings) w::apply_impair_option(c, "ntvarm/joint_state@state:" + s);
    for (const auto& s : command_settings) w::apply_impair_option(c, "ntvarm/joint_command@command:" + s);
    for (const auto& i : impair_options) w::apply_impair_option(c, i);
    c.resolve();
    o.summary_path = ntvarm::restart_output_path(c.summary, file.restart);
    o.restarted = file.restart > 0;
    ntvarm::setup_node_logging(c.name, common.log_level);
    o.domain_id = common.domain_id(app);
    o.loopback = common.loopback();
    o.participant = common.participant(c.name);
    if (check_only) {
      w::WireSummary s;
      s.node = c.name;
      s.mode = c.mode;
      s.seed = c.seed;
      s.dt = c.dt;
      for (const auto& r : c.relays) s.relays.push_back({r, c.input_topic(r), c.output_topic(r), {}});
      for (auto& r : s.relays) r.status.active = r.spec.impairments;
      std::printf("%s\n", s.to_json().c_str());
      return 0;
    }
    const w::WireSummary summary = w::run_wire_node(o);
    std::printf("%s\n", summary.to_json().c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "wire_node: error: %s\n", e.what());
    return 2;
  }
}
