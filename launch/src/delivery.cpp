#include "ntvarm/launch/delivery.hpp"

#include <cstdint>
#include <string>

namespace ntvarm::launch {

using nlohmann::json;

bool lossless_qos(const json& qos) {
  if (!qos.is_object() || qos.value("reliability", "") != "reliable") return false;
  if (qos.value("history", "") == "keep_all") return true;
  // A loop stream (QosProfile::never_blocking): volatile, at least 64 samples kept for retransmission. It
  // drops a sample only for a reader that fell that far behind, so a live recorder gets every one.
  const std::string depth = qos.value("depth", "");
  return qos.value("history", "") == "keep_last" && qos.value("durability", "") == "volatile" &&
         !depth.empty() && depth.find_first_not_of("0123456789") == std::string::npos &&
         (depth.size() > 2 || std::stoi(depth) >= 64);
}

namespace {

// A count: a non-negative integer (stored signed or unsigned, as parsed or built); anything else is none.
std::uint64_t count_or_zero(const json& j) {
  if (j.is_number_unsigned()) return j.get<std::uint64_t>();
  if (j.is_number_integer() && j.get<std::int64_t>() >= 0)
    return static_cast<std::uint64_t>(j.get<std::int64_t>());
  return 0;
}

}  // namespace

json delivery_report(const std::map<std::string, json>& node_summaries, const json& recorder_summary) {
  std::map<std::string, std::uint64_t> published;
  json missing = json::array();
  for (const auto& [node, summary] : node_summaries) {
    if (!summary.is_object()) {
      missing.push_back(node);
      continue;
    }
    const auto it = summary.find("published");
    if (it == summary.end() || !it->is_object()) continue;
    for (const auto& [topic, count] : it->items()) published[topic] += count_or_zero(count);
  }
  std::map<std::string, std::uint64_t> recorded;
  std::map<std::string, json> writer_qos;
  if (recorder_summary.is_object()) {
    if (const auto it = recorder_summary.find("topics"); it != recorder_summary.end() && it->is_object()) {
      for (const auto& [topic, count] : it->items()) recorded[topic] = count_or_zero(count);
    }
    if (const auto it = recorder_summary.find("writer_qos");
        it != recorder_summary.end() && it->is_object()) {
      for (const auto& [topic, qos] : it->items()) {
        if (qos.is_array()) writer_qos[topic] = qos;
      }
    }
  } else {
    missing.push_back("recorder");
  }
  json topics = json::object();
  std::uint64_t lost = 0, extra = 0, judged_topics = 0;
  const auto add_topic = [&](const std::string& topic) {
    if (topics.contains(topic)) return;
    const auto q = writer_qos.find(topic);
    bool judged = q != writer_qos.end() && !q->second.empty();
    if (judged) {
      for (const json& d : q->second) judged = judged && lossless_qos(d);
    }
    const std::uint64_t p = published.count(topic) ? published.at(topic) : 0;
    const std::uint64_t r = recorded.count(topic) ? recorded.at(topic) : 0;
    json t = {{"published", p},
              {"recorded", r},
              {"writer_qos", q != writer_qos.end() ? q->second : json::array()},
              {"judged", judged}};
    if (judged) {
      ++judged_topics;
      t["lost"] = p > r ? p - r : 0;
      lost += p > r ? p - r : 0;
      extra += r > p ? r - p : 0;  // recorded more than the nodes say: a writer the summaries do not cover
    }
    topics[topic] = t;
  };
  for (const auto& [topic, n] : published) add_topic(topic);
  for (const auto& [topic, n] : recorded) add_topic(topic);
  return {{"complete", missing.empty()},
          {"missing_summaries", missing},
          {"judged_topics", judged_topics},
          {"lost", lost},
          {"extra", extra},
          {"topics", topics}};
}

}  // namespace ntvarm::launch
