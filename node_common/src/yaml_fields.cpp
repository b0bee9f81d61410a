#include "ntvarm/node/yaml_fields.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

#include "ntvarm/node/yaml_checks.hpp"

namespace ntvarm {

YamlFields::YamlFields(std::string source, std::string key_prefix)
    : source_(std::move(source)), prefix_(std::move(key_prefix)) {}

void YamlFields::fail(const YAML::Node& node, const std::string& key, const std::string& what) const {
  const int line = node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
  throw YamlError(source_ + ":" + std::to_string(line) + ": " + prefix_ + key + ": " + what);
}

void YamlFields::only_keys(const YAML::Node& map, const std::string& where,
                           const std::set<std::string>& allowed) const {
  if (!map.IsMap()) fail(map, where, "expected a mapping");
  for (const auto& kv : map) {
    // YAML allows a sequence or a mapping as a key (`? [a, b]: 1`); no configuration has such a key.
    if (!kv.first.IsScalar()) fail(kv.first, where, "a key must be a plain name");
    const std::string key = kv.first.Scalar();
    if (!allowed.contains(key)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      fail(kv.first, where.empty() ? key : where + "." + key, "unknown key (allowed: " + list + ")");
    }
  }
}

YAML::Node YamlFields::required(const YAML::Node& map, const std::string& where,
                                const std::string& key) const {
  const YAML::Node value = map[key];
  if (!value) fail(map, where.empty() ? key : where + "." + key, "missing");
  return value;
}

double YamlFields::number(const YAML::Node& node, const std::string& key) const {
  if (!node.IsScalar()) fail(node, key, "expected a number");
  double v = 0.0;
  if (!YAML::convert<double>::decode(node, v)) fail(node, key, "'" + node.Scalar() + "' is not a number");
  if (!std::isfinite(v)) fail(node, key, "must be finite");
  return v;
}

std::uint64_t YamlFields::count(const YAML::Node& node, const std::string& key) const {
  const double v = number(node, key);
  if (v < 0.0 || v != std::floor(v) || v > 1e15) fail(node, key, "expected a non-negative whole number");
  return static_cast<std::uint64_t>(v);
}

bool YamlFields::boolean(const YAML::Node& node, const std::string& key) const {
  bool v = false;
  if (!node.IsScalar() || !YAML::convert<bool>::decode(node, v)) fail(node, key, "expected true or false");
  return v;
}

std::string YamlFields::text(const YAML::Node& node, const std::string& key) const {
  if (!node.IsScalar()) fail(node, key, "expected a string");
  return node.Scalar();
}

std::vector<double> YamlFields::numbers(const YAML::Node& node, const std::string& key) const {
  std::vector<double> out;
  if (node.IsScalar()) {
    out.push_back(number(node, key));
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      out.push_back(number(node[i], key + "[" + std::to_string(i) + "]"));
    if (out.empty()) fail(node, key, "empty list");
  } else {
    fail(node, key, "expected a number or a list of numbers");
  }
  return out;
}

YAML::Node parse_yaml(const std::string& text, const std::string& source) {
  check_yaml_nesting(text, source);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw YamlError(source + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  check_unique_keys(root, source);
  return root;
}

YAML::Node load_yaml_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw YamlError(path + ": cannot open the file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_yaml(text.str(), path);
}

}  // namespace ntvarm
