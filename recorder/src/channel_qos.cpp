#include "ntvarm/recorder/channel_qos.hpp"

#include <sstream>
#include <stdexcept>
#include <string>

namespace ntvarm::recorder {

namespace tp = transport;

mcap::KeyValueMap qos_to_metadata(const tp::QosProfile& qos) {
  mcap::KeyValueMap m;
  m["reliability"] = qos.reliability == tp::Reliability::reliable ? "reliable" : "best_effort";
  m["durability"] = qos.durability == tp::Durability::transient_local ? "transient_local" : "volatile";
  m["history"] = qos.history == tp::History::keep_all ? "keep_all" : "keep_last";
  m["depth"] = std::to_string(qos.depth);
  std::string partitions;
  for (const std::string& p : qos.partitions) partitions += (partitions.empty() ? "" : ",") + p;
  m["partitions"] = partitions;
  return m;
}

tp::QosProfile qos_from_metadata(const mcap::KeyValueMap& metadata) {
  tp::QosProfile q;
  auto bad = [](const std::string& key, const std::string& value) {
    return std::invalid_argument("channel metadata: unrecognised " + key + " '" + value + "'");
  };
  if (auto it = metadata.find("reliability"); it != metadata.end()) {
    if (it->second == "reliable") {
      q.reliability = tp::Reliability::reliable;
    } else if (it->second == "best_effort") {
      q.reliability = tp::Reliability::best_effort;
    } else {
      throw bad(it->first, it->second);
    }
  }
  if (auto it = metadata.find("durability"); it != metadata.end()) {
    if (it->second == "volatile") {
      q.durability = tp::Durability::volatile_data;
    } else if (it->second == "transient_local") {
      q.durability = tp::Durability::transient_local;
    } else {
      throw bad(it->first, it->second);
    }
  }
  if (auto it = metadata.find("history"); it != metadata.end()) {
    if (it->second == "keep_all") {
      q.history = tp::History::keep_all;
    } else if (it->second == "keep_last") {
      q.history = tp::History::keep_last;
    } else {
      throw bad(it->first, it->second);
    }
  }
  if (auto it = metadata.find("depth"); it != metadata.end()) {
    std::size_t used = 0;
    int depth = 0;
    try {
      depth = std::stoi(it->second, &used);
    } catch (const std::exception&) {
      throw bad(it->first, it->second);
    }
    if (used != it->second.size() || depth < 1) throw bad(it->first, it->second);
    q.depth = depth;
  }
  if (auto it = metadata.find("partitions"); it != metadata.end()) {
    std::istringstream in(it->second);
    for (std::string p; std::getline(in, p, ',');) {
      if (!p.empty()) q.partitions.push_back(p);
    }
  }
  return q;
}

}  // namespace ntvarm::recorder
