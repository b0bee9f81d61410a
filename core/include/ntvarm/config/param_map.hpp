// A format-free source of parameter values: key -> a number, a list of numbers, or a name. A configuration
// layer (YAML, a command line, Python) fills it; ParamMapReader reads it into a declared struct (field.hpp)
// strictly: an unknown key, a wrong size, a non-finite or out-of-range value or an unknown name is a
// ParamError naming the key.
#pragma once

#include <cstddef>
#include <initializer_list>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "ntvarm/config/field.hpp"

namespace ntvarm::config {

struct ParamValue {
  std::vector<double> numbers;  // used when !is_text
  std::string text;
  bool is_text = false;

  ParamValue() = default;
  ParamValue(std::initializer_list<double> values) : numbers(values) {}
  ParamValue(std::vector<double> values) : numbers(std::move(values)) {}
  ParamValue(std::string name) : text(std::move(name)), is_text(true) {}
  ParamValue(const char* name) : text(name), is_text(true) {}

  bool operator==(const ParamValue&) const = default;
};

using ParamMap = std::map<std::string, ParamValue>;

/// What was wrong, and with which key (empty: the map as a whole).
class ParamError : public std::invalid_argument {
 public:
  ParamError(const std::string& context, std::string key, std::string what);
  const std::string& key() const noexcept { return key_; }
  const std::string& what_alone() const noexcept { return what_; }

 private:
  std::string key_, what_;
};

class ParamMapReader final : public FieldVisitor {
 public:
  /// `context` starts every message ("make_controller(pd_gravity)"); `dof` checks joint-sized fields (0:
  /// unknown, sizes that depend on it are not checked).
  ParamMapReader(const ParamMap& values, std::size_t dof, std::string context);

  /// Throws ParamError for a key no field asked for.
  void finish() const;
  /// The fields visited so far, in order.
  const std::vector<std::string>& keys() const { return keys_; }

 protected:
  void number(const FieldInfo& info, double& value) override;
  void flag(const FieldInfo& info, bool& value) override;
  void count(const FieldInfo& info, std::uint64_t& value) override;
  void integer(const FieldInfo& info, std::int64_t& value) override;
  void text(const FieldInfo& info, std::string& value) override;
  void numbers(const FieldInfo& info, Eigen::VectorXd& value) override;
  void matrix(const FieldInfo& info, Eigen::MatrixXd& value) override;
  void indices(const FieldInfo& info, std::vector<std::size_t>& value) override;
  void texts(const FieldInfo& info, std::vector<std::string>& value) override;
  void external(const FieldInfo& info, const External& value) override;
  StructStart begin_struct(const FieldInfo& info) override;
  void end_struct(const FieldInfo& info) override;

 private:
  const ParamValue* find(const FieldInfo& info);
  const std::vector<double>& numbers_of(const FieldInfo& info, const ParamValue& v) const;
  [[noreturn]] void fail(const FieldInfo& info, const std::string& what) const;
  double whole(const FieldInfo& info, double v) const;

  const ParamMap& values_;
  std::size_t dof_;
  std::string context_;
  std::vector<std::string> keys_;
  // A nested struct given as a list of numbers: its fields take them in order.
  const FieldInfo* positional_ = nullptr;
  std::vector<double> positional_values_;
  std::size_t positional_next_ = 0;
};

}  // namespace ntvarm::config
