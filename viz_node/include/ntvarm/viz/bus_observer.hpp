// The viewer's side of the DDS bus: an observer participant (transport::as_observer) that finds every topic
// through discovery (or those matching a regex), as the recorder does, and hands each sample on as raw CDR
// with its type (recorder::known_types). Its readers are best-effort: a reliable writer never waits for the
// viewer's acknowledgements, so however slow (or dead) the viewer is, it cannot hold up the loop; on
// loopback what it misses is what DDS could not hand it at once.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include "ntvarm/recorder/known_types.hpp"
#include "ntvarm/transport/participant.hpp"
#include "ntvarm/transport/publication_monitor.hpp"
#include "ntvarm/transport/serialized_reader.hpp"
#include "ntvarm/transport/waitset.hpp"

namespace ntvarm::viz {

struct BusObserverOptions {
  std::string topics_regex;  // empty: every topic
  int reader_depth = 32;     // keep-last history of each best-effort reader
  std::function<void(const std::string&)> log;
};

struct ObservedSample {
  const std::string* topic;  // valid while the observer lives
  const recorder::KnownType* type;
  transport::SerializedSample sample;
  std::uint64_t receive_ns;  // CLOCK_REALTIME
};

class BusObserver {
 public:
  // `participant`: an observer's (transport::as_observer), its run partition set; on_topic: a topic is
  // subscribed (called before its first sample, with the string ObservedSample::topic will point to);
  // on_sample: each valid sample.
  BusObserver(transport::Participant participant, const BusObserverOptions& options,
              std::function<void(const std::string& topic, const recorder::KnownType& type)> on_topic,
              std::function<void(ObservedSample&)> on_sample);

  // Handles discovery and delivers the samples that arrive within `timeout` (the first call subscribes the
  // known types' default topics).
  void poll(std::chrono::milliseconds timeout);

  const transport::Participant& participant() const { return participant_; }
  std::uint64_t samples() const { return samples_; }
  const std::set<std::string>& skipped_topics() const { return skipped_; }

 private:
  struct Subscription {
    std::string topic;
    const recorder::KnownType* type;
    std::unique_ptr<transport::UntypedTopic> dds_topic;
    std::unique_ptr<transport::SerializedReader> reader;
  };

  bool wanted(const std::string& topic) const;
  void subscribe(const std::string& topic, const recorder::KnownType& type);

  BusObserverOptions o_;
  std::function<void(const std::string&, const recorder::KnownType&)> on_topic_;
  std::function<void(ObservedSample&)> on_sample_;
  transport::Participant participant_;
  transport::PublicationMonitor monitor_;
  transport::WaitSet waitset_;
  std::optional<std::regex> filter_;
  std::vector<std::unique_ptr<Subscription>> subscriptions_;
  std::map<std::string, const recorder::KnownType*> topic_types_;
  std::set<std::string> skipped_;
  std::vector<transport::SerializedSample> batch_;
  std::uint64_t samples_ = 0;
  bool started_ = false;
};

std::uint64_t realtime_ns();

}  // namespace ntvarm::viz
