// recorder: record a DDS domain into MCAP, play it back, inspect, export and repair recordings.
//   recorder record --output FILE [--domain D] [--topics REGEX] [--compression zstd|lz4|none] [--split-size
//   B]
//                   [--split-duration S] [--duration S] [--paused]   (or --config FILE: record_config.hpp)
//   recorder play FILE [--rate X] [--loop] [--start-offset S] [--topics REGEX] [--remap FROM=TO]...
//   [--paused]
//                 [--realtime-priority P] [--spin-us U]
//   recorder play FILE --lockstep --output OUT.mcap|OUT.csv
//   recorder info FILE
//   recorder export FILE --csv DIR [--topics REGEX]
//   recorder recover IN OUT
// Run control: SIGINT/SIGTERM stop (the file is finished properly), SIGUSR1 pause, SIGUSR2 resume, SIGHUP
// step one message while play is paused; on a terminal, play also reads space (pause/resume), s (step), q
// (quit).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <iostream>
#include <nlohmann/json.hpp>

#include "ntvarm/mcap/info.hpp"
#include "ntvarm/mcap/reader.hpp"
#include "ntvarm/mcap/recover.hpp"
#include "ntvarm/node/common_node_options.hpp"
#include "ntvarm/node/config_archives.hpp"
#include "ntvarm/node/config_options.hpp"
#include "ntvarm/node/node_logging.hpp"
#include "ntvarm/node/restart_paths.hpp"
#include "ntvarm/node/summary_file.hpp"
#include "ntvarm/recorder/channel_qos.hpp"
#include "ntvarm/recorder/csv_export.hpp"
#include "ntvarm/recorder/known_types.hpp"
#include "ntvarm/recorder/lockstep_replay.hpp"
#include "ntvarm/recorder/play.hpp"
#include "ntvarm/recorder/record.hpp"
#include "ntvarm/recorder/record_config.hpp"

namespace rec = ntvarm::recorder;

namespace {

void log_line(const std::string& line) {
  std::fprintf(stderr, "recorder: %s\n", line.c_str());
  std::fflush(stderr);
}

ntvarm::mcap::Compression compression_from(const std::string& name) {
  if (name == "none") return ntvarm::mcap::Compression::kNone;
  const auto c = ntvarm::mcap::parse_compression(name);
  if (!c || *c == ntvarm::mcap::Compression::kNone) {
    throw std::invalid_argument("--compression: unknown compression '" + name + "' (zstd, lz4 or none)");
  }
  return *c;
}

int print_info(const std::string& path) {
  ntvarm::mcap::Reader reader = ntvarm::mcap::Reader::open(path);
  // A scan of every message finds damage an indexed summary alone would not show.
  std::uint64_t scanned = 0;
  reader.for_each_message({}, ntvarm::mcap::ReadOrder::kFile,
                          [&](const ntvarm::mcap::MessageView&) { ++scanned; });
  const ntvarm::mcap::FileInfo info = reader.info();
  std::printf("%s", ntvarm::mcap::format_info(info).c_str());
  std::printf("channels:\n");
  bool problems = !info.issues.empty() || !reader.issues().empty();
  for (const auto& [id, channel] : reader.channels()) {
    const auto schema = reader.schemas().find(channel.schema_id);
    std::string error;
    const rec::KnownType* type =
        rec::resolve_channel(channel, schema == reader.schemas().end() ? nullptr : &schema->second, error);
    std::string qos;
    for (const char* key : {"reliability", "history", "depth", "durability", "partitions"}) {
      const auto it = channel.metadata.find(key);
      if (it != channel.metadata.end() && !it->second.empty())
        qos += std::string(qos.empty() ? "" : " ") + key + "=" + it->second;
    }
    std::printf("  %u %s  %s\n", id, channel.topic.c_str(), qos.c_str());
    if (type == nullptr) {
      std::printf("    cannot be decoded: %s\n", error.c_str());
      problems = true;
    }
  }
  std::printf("messages read: %llu\n", static_cast<unsigned long long>(scanned));
  if (reader.issues().size() > info.issues.size()) {
    std::printf("issues found while reading:\n");
    for (const auto& i : reader.issues())
      std::printf("  @%llu: %s\n", static_cast<unsigned long long>(i.offset), i.message.c_str());
  }
  return problems ? 3 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"recorder: record, play, inspect, export and recover MCAP recordings of the ntvarm DDS bus"};
  app.require_subcommand(1);
  ntvarm::CommonNodeOptions common;  // the recorder's log is its own (no --log-level)
  common.name = "recorder";
  common.name_help = "node name (announced in discovery; the DDS Security identity)";
  common.domain = ntvarm::domain_from_environment(0);
  ntvarm::add_bus_options(app, common);

  rec::RecordConfig rc;
  CLI::App* record = app.add_subcommand("record", "record the domain's topics into MCAP");
  record->fallthrough();  // --no-loopback after `record`, as the launcher writes the common flags
  record->add_option("--domain", common.domain, "DDS domain id");
  ntvarm::ConfigFileOptions file;
  ntvarm::add_config_file_options(*record, file, "recorder");
  const ntvarm::ConfigOptions record_flags(*record, rc);

  rec::PlayOptions po;
  rec::LockstepReplayOptions lo;
  bool lockstep = false;
  CLI::App* play = app.add_subcommand("play", "publish a recording");
  play->add_option("file", po.input)->required();
  play->add_option("--domain", common.domain, "DDS domain id");
  play->add_option("--rate", po.rate, "1 = recorded timing, 0 = as fast as possible")->capture_default_str();
  play->add_flag("--loop", po.loop, "start over at the end");
  play->add_option("--start-offset", po.start_offset_s, "skip the first S seconds");
  play->add_option("--topics", po.topics_regex, "play only topics matching this regex");
  ntvarm::add_remap_option(*play, common);
  play->add_flag("--paused", po.start_paused, "start paused (SIGUSR2 / space resumes, SIGHUP / s steps)");
  play->add_option("--realtime-priority", po.realtime_priority,
                   "run under SCHED_FIFO at this priority (1..99; 0: normal scheduling)")
      ->capture_default_str();
  std::int64_t spin_us = 0;
  play->add_option("--spin-us", spin_us, "busy-wait this many µs before each message's time (precise timing)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  play->add_flag("--lockstep", lockstep, "replay JointStates one at a time to a live controller");
  play->add_option("--output", lo.output, "--lockstep: commands received (.mcap or .csv)");
  play->add_option("--state-topic", lo.state_topic, "--lockstep: JointState topic")->capture_default_str();
  play->add_option("--command-topic", lo.command_topic, "--lockstep: JointCommand topic")
      ->capture_default_str();
  play->add_option(
      "--controller", lo.controller,
      "--lockstep: the controller node (by name) whose state reader to wait for (default: any reader)");
  play->add_option("--step-timeout", lo.step_timeout_s, "--lockstep: wall seconds to wait per step")
      ->capture_default_str();
  play->add_option("--start-timeout", lo.start_timeout_s, "--lockstep: wall seconds to wait for a controller")
      ->capture_default_str();

  std::string info_file;
  CLI::App* info = app.add_subcommand("info", "topics, types, counts, time span, compression");
  info->add_option("file", info_file)->required();

  std::string export_file, csv_dir, export_topics;
  CLI::App* exp = app.add_subcommand("export", "one CSV per topic");
  exp->add_option("file", export_file)->required();
  exp->add_option("--csv", csv_dir, "output directory")->required();
  exp->add_option("--topics", export_topics, "export only topics matching this regex");

  std::string recover_in, recover_out;
  CLI::App* recover = app.add_subcommand("recover", "rewrite a damaged or truncated file into a valid one");
  recover->add_option("input", recover_in)->required();
  recover->add_option("output", recover_out)->required();

  for (CLI::App* sub : {record, play}) ntvarm::add_identity_options(*sub, common);
  std::vector<std::string> wait_for;
  play->add_option("--wait-for", wait_for,
                   "before the first message, wait until every played channel's writer matched a reader of "
                   "this node (repeatable; by the name its participant announces; NAME@REGEX: only on the "
                   "channels whose topic matches REGEX)");
  play->add_option("--wait-for-timeout", po.wait_for_timeout_s, "--wait-for: seconds to wait, then fail")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  try {
    rec::RunControl control;
    rec::install_signal_handlers(control);
    if (*record) {
      if (!file.path.empty())
        ntvarm::read_yaml(ntvarm::load_yaml_file(file.path), ntvarm::YamlFields(file.path), "", rc);
      record_flags.apply(rc);
      if (rc.output.empty()) throw std::invalid_argument("record: no output file (--output or output:)");
      rec::RecordOptions ro;
      ro.output = ntvarm::restart_output_path(rc.output, file.restart);
      ro.topics_regex = rc.settings.topics;
      ro.compression = compression_from(rc.settings.compression);
      ro.split_bytes = rc.settings.split_size;
      ro.split_duration_s = rc.settings.split_duration;
      ro.subscribe_default_topics = rc.settings.default_topics;
      ro.duration_s = rc.duration;
      ro.start_paused = rc.paused;
      ro.batch = std::chrono::milliseconds(rc.settings.batch_ms);
      ro.domain_id = common.domain;
      ro.loopback = common.loopback();
      ro.participant = common.participant();
      ro.log = log_line;
      const rec::RecordSummary s = rec::record(ro, control);
      const std::string summary = s.to_json();
      std::printf("%s\n", summary.c_str());
      const std::string summary_path = ntvarm::restart_output_path(rc.summary, file.restart);
      if (!summary_path.empty()) ntvarm::write_summary_file(summary_path, summary);
      return 0;
    }
    if (*play) {
      if (lockstep) {
        lo.domain_id = common.domain;
        lo.loopback = common.loopback();
        lo.participant = common.participant();
        lo.input = po.input;
        lo.log = log_line;
        const rec::LockstepReplaySummary s = rec::lockstep_replay(lo, control);
        const nlohmann::ordered_json j = {{"states_sent", s.states_sent},
                                          {"commands_received", s.commands_received},
                                          {"unanswered_steps", s.unanswered_steps},
                                          {"wall_time_s", s.wall_time_s}};
        std::printf("%s\n", j.dump().c_str());
        return s.unanswered_steps == 0 ? 0 : 1;
      }
      po.domain_id = common.domain;
      po.loopback = common.loopback();
      po.participant = common.participant();
      po.topic_remap = common.topic_remap();
      po.wait_for = wait_for;
      po.spin = std::chrono::microseconds(spin_us);
      po.log = log_line;
      const rec::PlaySummary s = rec::play(po, control);
      for (const auto& i : s.issues) log_line(i);
      const nlohmann::ordered_json j = {{"published", s.published},
                                        {"passes", s.passes},
                                        {"issues", s.issues.size()},
                                        {"wall_time_s", s.wall_time_s}};
      std::printf("%s\n", j.dump().c_str());
      return s.issues.empty() ? 0 : 3;
    }
    if (*info) return print_info(info_file);
    if (*exp) {
      const rec::ExportSummary s = rec::export_csv(export_file, csv_dir, export_topics);
      for (const auto& [topic, path] : s.files) {
        std::printf("%s -> %s (%llu rows)\n", topic.c_str(), path.c_str(),
                    static_cast<unsigned long long>(s.rows_per_topic.at(topic)));
      }
      for (const auto& i : s.issues) log_line(i);
      return s.issues.empty() ? 0 : 3;
    }
    if (*recover) {
      const ntvarm::mcap::RecoverReport r = ntvarm::mcap::recover(recover_in, recover_out);
      std::printf("recovered %llu messages from %llu intact chunks into %s\n",
                  static_cast<unsigned long long>(r.messages), static_cast<unsigned long long>(r.chunks),
                  recover_out.c_str());
      for (const auto& i : r.issues) log_line("input @" + std::to_string(i.offset) + ": " + i.message);
      return 0;
    }
  } catch (const std::exception& e) {
    log_line(std::string("error: ") + e.what());
    return 2;
  }
  return 0;
}
