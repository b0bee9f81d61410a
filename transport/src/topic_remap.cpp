#include "ntvarm/transport/topic_remap.hpp"

#include <stdexcept>

namespace ntvarm::transport {
namespace {

void check_topic_name(const std::string& name, const std::string& rule) {
  if (name.empty()) throw std::invalid_argument("topic remap '" + rule + "': empty topic name");
  for (const char c : name) {
    const bool allowed = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                         c == '_' || c == '/' || c == '-' || c == '.';
    if (!allowed) {
      throw std::invalid_argument("topic remap '" + rule + "': character '" + std::string(1, c) +
                                  "' is not allowed in a topic name");
    }
  }
}

}  // namespace

TopicRemap TopicRemap::parse(const std::vector<std::string>& rules) {
  TopicRemap remap;
  for (const std::string& rule : rules) {
    const auto eq = rule.find('=');
    if (eq == std::string::npos) throw std::invalid_argument("topic remap '" + rule + "': expected FROM=TO");
    std::string from = rule.substr(0, eq);
    std::string to = rule.substr(eq + 1);
    check_topic_name(from, rule);
    check_topic_name(to, rule);
    if (remap.rules_.count(from) != 0) {
      throw std::invalid_argument("topic remap '" + rule + "': '" + from + "' is remapped twice");
    }
    remap.add(std::move(from), std::move(to));
  }
  return remap;
}

void TopicRemap::add(std::string from, std::string to) { rules_[std::move(from)] = std::move(to); }

std::string TopicRemap::resolve(std::string_view name) const {
  const auto it = rules_.find(name);
  return it == rules_.end() ? std::string(name) : it->second;
}

}  // namespace ntvarm::transport
