#pragma once

// Launch-time renaming of topics, so a node can be put behind a relay (wire_node) or next to a second robot's
// node set without a change to its code: the node asks for "ntvarm/joint_state", its participant resolves the
// name to, say, "wire/ntvarm/joint_state". The same idea as ROS remapping.

#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace ntvarm::transport {

class TopicRemap {
 public:
  TopicRemap() = default;

  // Each rule is "FROM=TO" with non-empty topic names; throws std::invalid_argument naming the bad rule
  // (missing '=', empty side, characters DDS does not allow, or two rules for the same FROM).
  static TopicRemap parse(const std::vector<std::string>& rules);

  void add(std::string from, std::string to);
  // The topic a node asking for `name` uses: the rule's target, or `name` itself.
  std::string resolve(std::string_view name) const;
  bool empty() const noexcept { return rules_.empty(); }
  const std::map<std::string, std::string, std::less<>>& rules() const noexcept { return rules_; }

 private:
  std::map<std::string, std::string, std::less<>> rules_;
};

}  // namespace ntvarm::transport
