#include "ntvarm/viz/bus_observer.hpp"

#include <ctime>
#include <stdexcept>

#include "ntvarm/msg/messages.hpp"

namespace ntvarm::viz {

namespace tp = transport;

std::uint64_t realtime_ns() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000ull + static_cast<std::uint64_t>(ts.tv_nsec);
}

BusObserver::BusObserver(tp::Participant participant, const BusObserverOptions& options,
                         std::function<void(const std::string&, const recorder::KnownType&)> on_topic,
                         std::function<void(ObservedSample&)> on_sample)
    : o_(options),
      on_topic_(std::move(on_topic)),
      on_sample_(std::move(on_sample)),
      participant_(std::move(participant)),
      monitor_(participant_),
      waitset_(participant_) {
  if (!o_.topics_regex.empty()) {
    try {
      filter_ = std::regex(o_.topics_regex);
    } catch (const std::regex_error& e) {
      throw std::invalid_argument("--topics: invalid regular expression '" + o_.topics_regex +
                                  "': " + e.what());
    }
  }
}

bool BusObserver::wanted(const std::string& topic) const {
  return !filter_ || std::regex_match(topic, *filter_);
}

void BusObserver::subscribe(const std::string& topic, const recorder::KnownType& type) {
  auto s = std::make_unique<Subscription>();
  s->topic = topic;
  s->type = &type;
  s->dds_topic = std::make_unique<tp::UntypedTopic>(participant_, *type.descriptor, topic);
  // NodeStatus is written across runs (how runs find each other): read where it is written.
  tp::QosProfile qos = tp::QosProfile::best_effort(o_.reader_depth);
  if (type.name == msg::MessageTraits<msg::NodeStatus>::type_name) qos = qos.across_runs();
  s->reader = std::make_unique<tp::SerializedReader>(participant_, *s->dds_topic, qos);
  waitset_.attach(*s->reader, static_cast<std::int64_t>(subscriptions_.size()));
  topic_types_[topic] = &type;
  subscriptions_.push_back(std::move(s));
  on_topic_(subscriptions_.back()->topic, type);  // the stable name ObservedSample::topic points to
  if (o_.log) o_.log("subscribed '" + topic + "' [" + std::string(type.name) + "]");
}

void BusObserver::poll(std::chrono::milliseconds timeout) {
  if (!started_) {
    // The known types' default topics from the start: a client sees them before any writer appears.
    started_ = true;
    for (const recorder::KnownType& t : recorder::known_types()) {
      const std::string topic(t.default_topic);
      if (wanted(topic)) subscribe(topic, t);
    }
  }
  for (const tp::DiscoveredPublication& p : monitor_.take()) {
    if (!p.alive || p.local || !wanted(p.topic_name)) continue;
    const recorder::KnownType* type = recorder::find_type(p.type_name);
    const auto known = topic_types_.find(p.topic_name);
    if (type == nullptr || (known != topic_types_.end() && known->second != type)) {
      if (skipped_.insert(p.topic_name + " (" + p.type_name + ")").second && o_.log)
        o_.log("skipping topic '" + p.topic_name + "' of type '" + p.type_name + "'");
      continue;
    }
    if (known == topic_types_.end()) subscribe(p.topic_name, *type);
  }
  for (const std::int64_t token : waitset_.wait(timeout)) {
    if (token < 0) continue;
    Subscription& s = *subscriptions_.at(static_cast<std::size_t>(token));
    while (s.reader->take_serialized(batch_, 64) > 0) {
      const std::uint64_t now = realtime_ns();
      for (tp::SerializedSample& sample : batch_) {
        if (!sample.info.valid_data) continue;
        ++samples_;
        ObservedSample observed{&s.topic, s.type, std::move(sample), now};
        on_sample_(observed);
      }
    }
  }
}

}  // namespace ntvarm::viz
