#include "ntvarm/node/observers.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "ntvarm/node/saturating_seconds.hpp"

namespace ntvarm::node {

bool Observer::reads(const std::string& topic) const { return !topics || std::regex_match(topic, *topics); }

Observer parse_observer(const std::string& spec) {
  Observer o;
  o.spec = spec;
  const auto at = spec.find('@');
  o.node = spec.substr(0, at);
  if (o.node.empty() || o.node.size() > 31)
    throw std::invalid_argument("observer '" + spec + "': the node name must have 1 to 31 characters");
  if (at != std::string::npos) {
    try {
      o.topics.emplace(spec.substr(at + 1), std::regex::ECMAScript);
    } catch (const std::regex_error& e) {
      throw std::invalid_argument("observer '" + spec + "': invalid regular expression (" + e.what() + ")");
    }
  }
  return o;
}

std::vector<Observer> parse_observers(const std::vector<std::string>& specs) {
  std::vector<Observer> out;
  for (const std::string& s : specs) out.push_back(parse_observer(s));
  return out;
}

void need_observers(PeerMatches& matches, const std::vector<const transport::WriterBase*>& writers,
                    const std::vector<Observer>& observers) {
  for (const transport::WriterBase* w : writers) {
    std::vector<std::string> nodes;
    for (const Observer& o : observers) {
      if (o.reads(w->topic_name())) nodes.push_back(o.node);
    }
    matches.need(*w, nodes);
  }
}

ObserverWait observer_wait(double start_timeout_s, bool restarted) {
  const std::chrono::nanoseconds timeout = seconds_to_ns(start_timeout_s);
  if (!restarted) return {timeout, true};
  return {std::min<std::chrono::nanoseconds>(timeout, std::chrono::seconds(2)), false};
}

void FailureAnnouncement::announce(const std::string& why) const {
  publish(why);
  status.wait_for_acknowledgments(std::chrono::milliseconds(500));
}

namespace {

void wait_or_throw(const transport::Participant& participant,
                   const std::vector<const transport::WriterBase*>& writers,
                   const std::vector<Observer>& observers, const std::string& who, ObserverWait wait,
                   const std::function<bool()>& stop) {
  PeerMatches matches(participant);
  need_observers(matches, writers, observers);
  const std::vector<std::string> missing = matches.wait(who, wait.timeout, stop);
  if (missing.empty() || stop()) return;
  std::string text;
  for (const std::string& m : missing) text += (text.empty() ? "" : ", ") + m;
  std::ostringstream seconds;
  seconds << std::chrono::duration<double>(wait.timeout).count();
  const std::string what =
      who + ": no match with the named observers " + text + " after " + seconds.str() + " s";
  if (!wait.required) {
    spdlog::warn("{} (restarted: going on; what they read before they match does not reach them)", what);
    return;
  }
  throw std::runtime_error(what + ": what they read would not reach them whole (observers)");
}

}  // namespace

void wait_for_observers(const transport::Participant& participant,
                        const std::vector<const transport::WriterBase*>& writers,
                        const std::vector<Observer>& observers, const std::string& who, ObserverWait wait,
                        const std::function<bool()>& stop, const FailureAnnouncement& failed) {
  if (observers.empty()) return;
  try {
    wait_or_throw(participant, writers, observers, who, wait, stop);
  } catch (const std::runtime_error& e) {
    failed.announce(e.what());
    throw;
  }
}

}  // namespace ntvarm::node
