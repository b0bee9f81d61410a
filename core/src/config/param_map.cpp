#include "ntvarm/config/param_map.hpp"

#include <cmath>

namespace ntvarm::config {

ParamError::ParamError(const std::string& context, std::string key, std::string what)
    : std::invalid_argument(context + ": parameter '" + key + "': " + what),
      key_(std::move(key)),
      what_(std::move(what)) {}

ParamMapReader::ParamMapReader(const ParamMap& values, std::size_t dof, std::string context)
    : values_(values), dof_(dof), context_(std::move(context)) {}

void ParamMapReader::fail(const FieldInfo& info, const std::string& what) const {
  throw ParamError(context_, positional_ ? positional_->name : info.name, what);
}

const ParamValue* ParamMapReader::find(const FieldInfo& info) {
  if (positional_) return nullptr;  // handled by the callers that take positional numbers
  keys_.push_back(info.name);
  const auto it = values_.find(info.name);
  if (it == values_.end()) {
    if (info.required) fail(info, "is missing");
    return nullptr;
  }
  return &it->second;
}

const std::vector<double>& ParamMapReader::numbers_of(const FieldInfo& info, const ParamValue& v) const {
  if (v.is_text) fail(info, "'" + v.text + "' is not a number");
  for (double x : v.numbers) {
    if (std::isnan(x) || (std::isinf(x) && !info.allow_infinite)) fail(info, "has a non-finite value");
  }
  return v.numbers;
}

double ParamMapReader::whole(const FieldInfo& info, double v) const {
  if (v != std::floor(v)) fail(info, "expects a whole number, got " + number_text(v));
  if (const auto e = range_error(info, v)) fail(info, *e);
  return v;
}

void ParamMapReader::number(const FieldInfo& info, double& value) {
  if (positional_) {
    if (positional_next_ < positional_values_.size()) {
      const double v = positional_values_[positional_next_++];
      if (std::isnan(v) || (std::isinf(v) && !info.allow_infinite)) fail(info, "has a non-finite value");
      if (const auto e = range_error(info, v)) fail(info, info.name + " " + *e);
      value = v;
    }
    return;
  }
  const ParamValue* v = find(info);
  if (!v) return;
  const auto& n = numbers_of(info, *v);
  if (n.size() != 1) fail(info, "expects 1 value, got " + std::to_string(n.size()));
  if (const auto e = range_error(info, n[0])) fail(info, *e);
  value = n[0];
}

void ParamMapReader::flag(const FieldInfo& info, bool& value) {
  if (positional_) fail(info, "cannot be given as a list");
  const ParamValue* v = find(info);
  if (!v) return;
  if (v->is_text) {
    if (v->text != "true" && v->text != "false") fail(info, "expects true or false (or 0 or 1)");
    value = v->text == "true";
    return;
  }
  if (v->numbers.size() != 1 || (v->numbers[0] != 0.0 && v->numbers[0] != 1.0))
    fail(info, "expects 0 or 1 (or true or false)");
  value = v->numbers[0] == 1.0;
}

void ParamMapReader::count(const FieldInfo& info, std::uint64_t& value) {
  if (positional_) fail(info, "cannot be given as a list");
  const ParamValue* v = find(info);
  if (!v) return;
  const auto& n = numbers_of(info, *v);
  if (n.size() != 1) fail(info, "expects 1 value, got " + std::to_string(n.size()));
  if (n[0] < 0.0) fail(info, "expects a non-negative whole number");
  value = static_cast<std::uint64_t>(whole(info, n[0]));
}

void ParamMapReader::integer(const FieldInfo& info, std::int64_t& value) {
  if (positional_) fail(info, "cannot be given as a list");
  const ParamValue* v = find(info);
  if (!v) return;
  const auto& n = numbers_of(info, *v);
  if (n.size() != 1) fail(info, "expects 1 value, got " + std::to_string(n.size()));
  value = static_cast<std::int64_t>(whole(info, n[0]));
}

void ParamMapReader::text(const FieldInfo& info, std::string& value) {
  if (positional_) fail(info, "cannot be given as a list");
  const ParamValue* v = find(info);
  if (!v) return;
  if (!v->is_text) {
    fail(info, info.choices.empty() ? "expects a name" : "expects a name (" + *choice_error(info, "") + ")");
  }
  if (const auto e = choice_error(info, v->text)) fail(info, *e);
  value = v->text;
}

void ParamMapReader::numbers(const FieldInfo& info, Eigen::VectorXd& value) {
  if (positional_) fail(info, "cannot be given as a list");
  const ParamValue* v = find(info);
  if (!v) return;
  const auto& n = numbers_of(info, *v);
  if (!size_allowed(info, n.size(), dof_))
    fail(info, "expects " + shape_text(info) + " values (n = " + std::to_string(dof_) + "), got " +
                   std::to_string(n.size()));
  for (double x : n) {
    if (const auto e = range_error(info, x)) fail(info, *e);
  }
  value = Eigen::Map<const Eigen::VectorXd>(n.data(), static_cast<Eigen::Index>(n.size()));
}

void ParamMapReader::matrix(const FieldInfo& info, Eigen::MatrixXd& value) {
  Eigen::VectorXd values;
  numbers(info, values);
  if (values.size() > 0) value = matrix_from_values(info, values, dof_);
}

void ParamMapReader::indices(const FieldInfo& info, std::vector<std::size_t>& value) {
  if (positional_) fail(info, "cannot be given as a list");
  const ParamValue* v = find(info);
  if (!v) return;
  value.clear();
  for (double x : numbers_of(info, *v)) {
    if (x < 0.0 || x != std::floor(x)) fail(info, "expects non-negative whole numbers");
    if (const auto e = range_error(info, x)) fail(info, *e);
    value.push_back(static_cast<std::size_t>(x));
  }
}

void ParamMapReader::texts(const FieldInfo& info, std::vector<std::string>& value) {
  if (positional_) fail(info, "cannot be given as a list");
  const ParamValue* v = find(info);
  if (!v) return;
  if (!v->is_text) fail(info, "expects a name");
  if (const auto e = choice_error(info, v->text)) fail(info, *e);
  value = {v->text};
}

void ParamMapReader::external(const FieldInfo& info, const External&) {
  if (find(info)) fail(info, "cannot be given as a parameter");
}

FieldVisitor::StructStart ParamMapReader::begin_struct(const FieldInfo& info) {
  if (positional_) fail(info, "cannot be given as a list");
  const ParamValue* v = find(info);
  if (!v) return StructStart::skip;
  positional_values_ = numbers_of(info, *v);
  if (positional_values_.empty()) fail(info, "expects numbers (" + info.positional + ")");
  positional_ = &info;
  positional_next_ = 0;
  return StructStart::from_default;
}

void ParamMapReader::end_struct(const FieldInfo& info) {
  if (positional_ != &info) return;
  const std::size_t used = positional_next_, given = positional_values_.size();
  positional_ = nullptr;
  if (used < given)
    fail(info, "expects at most " + std::to_string(used) + " values (" + info.positional + "), got " +
                   std::to_string(given));
}

void ParamMapReader::finish() const {
  const std::set<std::string> known(keys_.begin(), keys_.end());
  for (const auto& [key, value] : values_) {
    if (!known.contains(key)) {
      std::string list;
      for (const auto& k : keys_) list += (list.empty() ? "" : ", ") + k;
      throw ParamError(context_, key, "is unknown (known: " + list + ")");
    }
  }
}

}  // namespace ntvarm::config
