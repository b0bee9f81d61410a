// The recording node's configuration (`recorder record`), declared once (ntvarm/config/field.hpp):
// `recorder record --config FILE` reads it, its flags are generated from it (ntvarm/node/config_options.hpp),
// `ntv describe node recorder` lists it. A scenario's `recorder:` section is RecorderSettings (there, topics
// defaults to "ntvarm/.*|wire/.*"); the launcher fills in the rest and writes <run>/recorder.yaml:
//
//   output: recording.mcap
//   topics: "ntvarm/.*|wire/.*"
//   compression: zstd
//   summary: recorder_summary.json
#pragma once

#include <cstdint>
#include <string>

#include "ntvarm/config/field.hpp"

namespace ntvarm::recorder {

struct RecorderSettings {
  std::string topics;
  std::string compression = "zstd";
  std::uint64_t split_size = 0;
  double split_duration = 0.0;
  bool default_topics = true;
  std::uint64_t batch_ms = 0;

  template <class Archive>
  void Serialize(Archive* a) {
    a->Visit(
        NTVARM_FIELD(topics).doc("record only topics matching this regex (whole name; empty: every topic)"));
    a->Visit(NTVARM_FIELD(compression).doc("chunk compression").choices({"zstd", "lz4", "none"}));
    a->Visit(NTVARM_FIELD(split_size).doc("start a new file after this many bytes (0: never)").unit("B"));
    a->Visit(NTVARM_FIELD(split_duration)
                 .doc("start a new file after this much log time (0: never)")
                 .unit("s")
                 .non_negative());
    a->Visit(NTVARM_FIELD(default_topics)
                 .doc("readers on the known types' default topics from the start (false: through discovery "
                      "only)"));
    a->Visit(NTVARM_FIELD(batch_ms)
                 .doc("take at most once per this long (fewer wake-ups; log times later by up to as much)")
                 .unit("ms")
                 .max(1000));
  }
};

struct RecordConfig {
  RecorderSettings settings;
  std::string output;
  double duration = 0.0;
  bool paused = false;
  std::string summary;

  template <class Archive>
  void Serialize(Archive* a) {
    settings.Serialize(a);
    a->Visit(NTVARM_FIELD(output).doc("output file (a stem when splitting)"));
    a->Visit(
        NTVARM_FIELD(duration).doc("stop after this long (0: on SIGINT/SIGTERM)").unit("s").non_negative());
    a->Visit(NTVARM_FIELD(paused).doc("start paused (SIGUSR2 resumes)"));
    a->Visit(
        NTVARM_FIELD(summary).doc("summary JSON (counts and writer QoS per topic; empty: printed only)"));
  }
};

}  // namespace ntvarm::recorder
