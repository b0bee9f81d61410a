// Named observers: nodes outside the loop, the run's recorder say, that must get whole what a node writes on
// the topics they read. A writer keeps its samples only for the readers it has matched (a volatile reader
// gets nothing written before; a latched one only the last few), so a node says READY, and writes its first
// status, only once each of its writers has matched, on its own side, a reader of every named observer that
// reads its topic: by the node name the observer's participant announces, never by a count of readers.
#pragma once

#include <chrono>
#include <functional>
#include <optional>
#include <regex>
#include <string>
#include <vector>

#include "ntvarm/node/peer_matches.hpp"
#include "ntvarm/transport/writer.hpp"

namespace ntvarm::node {

struct Observer {
  std::string node;
  std::string spec;                  // as given, for messages
  std::optional<std::regex> topics;  // the topics (each as a whole) it reads; none: every topic
  bool reads(const std::string& topic) const;
};

/// "NAME" (it reads every topic) or "NAME@REGEX" (the topics REGEX matches as a whole), as
/// `recorder play --wait-for` takes them. Throws std::invalid_argument naming the spec.
Observer parse_observer(const std::string& spec);
std::vector<Observer> parse_observers(const std::vector<std::string>& specs);

/// Adds to `matches`: each of `writers` must have matched a reader of every observer that reads its topic.
void need_observers(PeerMatches& matches, const std::vector<const transport::WriterBase*>& writers,
                    const std::vector<Observer>& observers);

/// How long a node waits for its observers, and whether one still missing then fails it. A first start
/// waits `start_timeout_s` and fails. A restarted node (the launcher's --restart) waits at most 2 s and goes
/// on with a warning: the observer may have died meanwhile (a tolerated recorder), which a new node cannot
/// learn from its status (a latched status leaves with its writer), and what it missed is then gone anyway.
struct ObserverWait {
  std::chrono::nanoseconds timeout;
  bool required = true;
};
ObserverWait observer_wait(double start_timeout_s, bool restarted);

/// How a node says it failed: `publish(why)` writes its FAILED NodeStatus on `status`, which then has up to
/// 500 ms to reach its readers (the launcher reads why from it) before the node goes on to stop.
struct FailureAnnouncement {
  std::function<void(const std::string& why)> publish;
  const transport::WriterBase& status;
  void announce(const std::string& why) const;
};

/// Waits until each of `writers` matched a reader of every observer that reads its topic, `stop()` holds, or
/// the wait's timeout ends; then, if the wait is required, throws std::runtime_error naming every observer
/// still missing and on which topic ("WHO: no match with the named observers 'recorder' (reader of
/// 'ntvarm/controller_status') after 30 s ..."), else warns so. Says what it waits for every 2 s. Whatever
/// std::runtime_error it throws is announced through `failed` first.
void wait_for_observers(const transport::Participant& participant,
                        const std::vector<const transport::WriterBase*>& writers,
                        const std::vector<Observer>& observers, const std::string& who, ObserverWait wait,
                        const std::function<bool()>& stop, const FailureAnnouncement& failed);

}  // namespace ntvarm::node
