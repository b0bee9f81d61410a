#include "ntvarm/node/yaml_checks.hpp"

#include <map>
#include <vector>

#include "ntvarm/node/yaml_fields.hpp"

namespace ntvarm {
namespace {

int line_of(const YAML::Node& node) { return node.Mark().line >= 0 ? node.Mark().line + 1 : 0; }

struct Walk {
  const std::string& source;
  std::size_t visited = 0;

  void node(const YAML::Node& n, const std::string& path, std::size_t depth) {
    if (++visited > kMaxYamlNodes) {
      throw YamlError(source + ":" + std::to_string(line_of(n)) + ": more than " +
                      std::to_string(kMaxYamlNodes) + " nodes (aliases expanding?)");
    }
    if (depth > kMaxYamlNesting) {
      throw YamlError(source + ":" + std::to_string(line_of(n)) + ": nested deeper than " +
                      std::to_string(kMaxYamlNesting) + " levels");
    }
    if (n.IsSequence()) {
      std::size_t i = 0;
      for (const YAML::Node& item : n) node(item, path + "[" + std::to_string(i++) + "]", depth + 1);
    } else if (n.IsMap()) {
      std::map<std::string, int> first_line;
      for (const auto& kv : n) {
        // YAML allows a sequence, a mapping or nothing as a key (`? [a, b]: 1`); no configuration has one.
        if (!kv.first.IsScalar()) {
          throw YamlError(source + ":" + std::to_string(line_of(kv.first)) + ": " +
                          (path.empty() ? std::string("top level") : path) + ": a key must be a plain name");
        }
        const std::string key = kv.first.Scalar();
        const std::string where = path.empty() ? key : path + "." + key;
        const auto [it, inserted] = first_line.emplace(key, line_of(kv.first));
        if (!inserted) {
          throw YamlError(source + ":" + std::to_string(line_of(kv.first)) + ": " + where +
                          ": duplicate key (first at line " + std::to_string(it->second) +
                          "; YAML keeps only one of them)");
        }
        node(kv.first, where, depth + 1);
        node(kv.second, where, depth + 1);
      }
    }
  }
};

}  // namespace

void check_yaml_nesting(const std::string& text, const std::string& source) {
  std::size_t depth = 0, line = 1;
  char quote = 0;
  bool comment = false;
  for (const char c : text) {
    if (c == '\n') {
      ++line;
      comment = false;  // a quoted scalar may span lines: the quote stays open
      continue;
    }
    if (comment) continue;
    if (quote != 0) {
      if (c == quote) quote = 0;
      continue;
    }
    if (c == '#') {
      comment = true;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxYamlNesting) {
        throw YamlError(source + ":" + std::to_string(line) + ": nested deeper than " +
                        std::to_string(kMaxYamlNesting) + " levels");
      }
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
}

void check_unique_keys(const YAML::Node& root, const std::string& source) {
  Walk walk{source};
  walk.node(root, "", 0);
}

}  // namespace ntvarm
