#include "ntvarm/launch/scenario_overrides.hpp"

#include <stdexcept>

namespace ntvarm::launch {
namespace {

struct PathPart {
  std::string key;
  long index = -1;  // >= 0: list item
};

std::vector<PathPart> parse_path(const std::string& path, const std::string& what) {
  std::vector<PathPart> parts;
  std::size_t i = 0;
  while (i < path.size()) {
    if (path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos || close == i + 1)
        throw std::invalid_argument(what + ": unclosed [ in the path");
      try {
        parts.push_back({"", std::stol(path.substr(i + 1, close - i - 1))});
      } catch (const std::exception&) {
        throw std::invalid_argument(what + ": a list index must be a number");
      }
      i = close + 1;
      if (i < path.size() && path[i] == '.') ++i;
      continue;
    }
    const std::size_t end = path.find_first_of(".[", i);
    const std::string key = path.substr(i, end == std::string::npos ? std::string::npos : end - i);
    if (key.empty()) throw std::invalid_argument(what + ": empty key in the path");
    parts.push_back({key, -1});
    i = end == std::string::npos ? path.size() : (path[end] == '.' ? end + 1 : end);
  }
  if (parts.empty()) throw std::invalid_argument(what + ": empty path");
  return parts;
}

}  // namespace

void apply_overrides(YAML::Node& document, const std::vector<std::string>& overrides) {
  for (const std::string& o : overrides) {
    const std::size_t eq = o.find('=');
    if (eq == std::string::npos) throw std::invalid_argument("override '" + o + "': expected PATH=VALUE");
    const std::vector<PathPart> parts = parse_path(o.substr(0, eq), "override '" + o + "'");
    YAML::Node value;
    try {
      value = YAML::Load(o.substr(eq + 1));
    } catch (const YAML::Exception& e) {
      throw std::invalid_argument("override '" + o + "': the value is not YAML: " + e.msg);
    }
    // yaml-cpp nodes are references: walking with operator[] on non-const nodes creates missing mappings.
    YAML::Node node = document;
    for (std::size_t i = 0; i < parts.size(); ++i) {
      const PathPart& p = parts[i];
      YAML::Node next;
      if (p.index >= 0) {
        if (!node.IsSequence() || static_cast<std::size_t>(p.index) >= node.size()) {
          throw std::invalid_argument("override '" + o + "': no list item [" + std::to_string(p.index) + "]");
        }
        next = node[static_cast<std::size_t>(p.index)];
      } else {
        if (node.IsDefined() && !node.IsNull() && !node.IsMap()) {
          throw std::invalid_argument("override '" + o + "': '" + p.key +
                                      "' is inside a value that is not a mapping");
        }
        next = node[p.key];
      }
      if (i + 1 == parts.size()) {
        next = value;
      }
      node.reset(next);
    }
  }
}

}  // namespace ntvarm::launch
