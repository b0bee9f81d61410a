// Strict reading of YAML configuration files (controller configurations, scenarios): every error names the
// file, the 1-based line of the offending node and the key path, as "file:line: key: what".
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace ntvarm {

class YamlError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

class YamlFields {
 public:
  /// `key_prefix` is put before every key path in messages ("controller." when the mapping read is the
  /// `controller:` section of a larger file).
  explicit YamlFields(std::string source, std::string key_prefix = "");

  const std::string& source() const noexcept { return source_; }

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key, const std::string& what) const;
  /// Fails on the first key of `map` not in `allowed` (and when `map` is not a mapping).
  void only_keys(const YAML::Node& map, const std::string& where, const std::set<std::string>& allowed) const;
  /// Fails when `map` lacks `key`; returns the value.
  YAML::Node required(const YAML::Node& map, const std::string& where, const std::string& key) const;

  double number(const YAML::Node& node, const std::string& key) const;        // finite
  std::uint64_t count(const YAML::Node& node, const std::string& key) const;  // whole, >= 0
  bool boolean(const YAML::Node& node, const std::string& key) const;
  std::string text(const YAML::Node& node, const std::string& key) const;
  /// A number or a non-empty list of numbers.
  std::vector<double> numbers(const YAML::Node& node, const std::string& key) const;

 private:
  std::string source_;
  std::string prefix_;
};

/// Parses text, turning a syntax error into a YamlError "source:line: what".
YAML::Node parse_yaml(const std::string& text, const std::string& source);
/// Reads and parses a file; a missing file is a YamlError too.
YAML::Node load_yaml_file(const std::string& path);

}  // namespace ntvarm
