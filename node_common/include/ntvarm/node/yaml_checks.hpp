// What yaml-cpp accepts silently and a configuration file must not hold: a key given twice in one mapping
// (yaml-cpp keeps the first and drops the second without a word), and nesting or alias expansion deep or
// wide enough to exhaust the stack or the memory of whoever walks the document.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <string>

namespace ntvarm {

inline constexpr std::size_t kMaxYamlNesting = 100;    // flow or block levels
inline constexpr std::size_t kMaxYamlNodes = 1000000;  // nodes visited, aliases counted each time used

/// Throws YamlError "source:line: what" when `text` nests [ or { deeper than kMaxYamlNesting (checked on the
/// text, before the parser, which recurses once per level).
void check_yaml_nesting(const std::string& text, const std::string& source);

/// Throws YamlError "source:line: key: duplicate key (first at line N)" for the first mapping that holds a
/// key twice, and for a document of more than kMaxYamlNodes nodes.
void check_unique_keys(const YAML::Node& root, const std::string& source);

}  // namespace ntvarm
