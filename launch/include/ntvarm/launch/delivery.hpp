// Did every sample published on a reliable keep-all topic or loop stream reach the recorder? The nodes report
// what their writers wrote per topic (summary "published"), the recorder what it recorded per topic and the
// QoS of the writers it saw (summary "topics", "writer_qos"). Latched keep-last topics (status) may
// legitimately replace samples, so only topics whose writers are all lossless_qos are judged.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <string>

namespace ntvarm::launch {

/// `node_summaries`: node name -> its summary JSON (null when the node wrote none, e.g. killed).
/// Returns {"complete": every node wrote a summary, "missing_summaries": [...], "judged_topics": n,
///          "lost": sum over judged topics of published - recorded, "extra": sum of recorded - published,
///          "topics": {topic: {"published", "recorded", "writer_qos": [...], "judged", "lost"}}}.
/// The recorder's writer_qos entries are channel-metadata objects ({"reliability", "history", ...}).
/// A topic the recorder saw no writer of (filtered out, unknown type) is listed unjudged.
nlohmann::json delivery_report(const std::map<std::string, nlohmann::json>& node_summaries,
                               const nlohmann::json& recorder_summary);

/// Whether a writer's QoS (a channel-metadata object of the recorder's summary) is reliable keep-all, or a
/// loop stream (reliable, volatile, keep-last of at least 64: QosProfile::never_blocking).
bool lossless_qos(const nlohmann::json& qos);

}  // namespace ntvarm::launch
