#include "ntvarm/config/field.hpp"

#include <charconv>
#include <cmath>

namespace ntvarm::config {

namespace {
constexpr std::size_t kParametersPerLink = 10;  // the inertial parameters of one link (model.hpp)
}

std::string shape_text(const FieldInfo& info) {
  switch (info.shape) {
    case Shape::scalar:
      return "";
    case Shape::any:
      return "any";
    case Shape::one_or_per_joint:
      return "1 or n";
    case Shape::per_joint:
      return "n";
    case Shape::per_parameter:
      return "10 n";
    case Shape::one_or_per_parameter:
      return "1 or 10 n";
    case Shape::fixed:
      return std::to_string(info.fixed_size);
    case Shape::diagonal:
      return "1 or n (diagonal)";
    case Shape::flattened:
      return "n x (" + info.columns_text + "), column-major";
  }
  return "";
}

bool size_allowed(const FieldInfo& info, std::size_t size, std::size_t dof) {
  const bool known = dof > 0;
  switch (info.shape) {
    case Shape::scalar:
      return size == 1;
    case Shape::any:
      return true;
    case Shape::one_or_per_joint:
    case Shape::diagonal:
      return size == 1 || !known || size == dof;
    case Shape::per_joint:
      return !known || size == dof;
    case Shape::per_parameter:
      return known ? size == kParametersPerLink * dof : size % kParametersPerLink == 0;
    case Shape::one_or_per_parameter:
      return size == 1 || (known ? size == kParametersPerLink * dof : size % kParametersPerLink == 0);
    case Shape::fixed:
      return size == info.fixed_size;
    case Shape::flattened:
      return !known || (info.columns && size == dof * info.columns(dof));
  }
  return false;
}

std::string number_text(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "nan";
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, result.ptr);
}

std::string range_text(const FieldInfo& info) {
  if (info.min && info.max) {
    return std::string(info.min_open ? "(" : "[") + number_text(*info.min) + ", " + number_text(*info.max) +
           (info.max_open ? ")" : "]");
  }
  if (info.min) return std::string(info.min_open ? "> " : ">= ") + number_text(*info.min);
  if (info.max) return std::string(info.max_open ? "< " : "<= ") + number_text(*info.max);
  return "";
}

std::optional<std::string> range_error(const FieldInfo& info, double value) {
  if (std::isnan(value)) return "must be a number";
  if (std::isinf(value) && !info.allow_infinite) return "must be finite";
  const bool below = info.min && (info.min_open ? value <= *info.min : value < *info.min);
  const bool above = info.max && (info.max_open ? value >= *info.max : value > *info.max);
  if (below || above) return "must be " + range_text(info) + ", got " + number_text(value);
  return std::nullopt;
}

std::optional<std::string> choice_error(const FieldInfo& info, const std::string& value) {
  if (info.choices.empty()) return std::nullopt;
  for (const auto& c : info.choices) {
    if (c == value) return std::nullopt;
  }
  std::string list;
  for (std::size_t i = 0; i < info.choices.size(); ++i) {
    list += (i == 0 ? "" : i + 1 == info.choices.size() ? " or " : ", ") + info.choices[i];
  }
  return "expected " + list + ", got '" + value + "'";
}

Eigen::MatrixXd matrix_from_values(const FieldInfo& info, const Eigen::VectorXd& values, std::size_t dof) {
  const auto n = static_cast<Eigen::Index>(dof);
  if (info.shape == Shape::diagonal) {
    if (values.size() == 1) return values(0) * Eigen::MatrixXd::Identity(n, n);
    return values.asDiagonal();
  }
  if (info.shape == Shape::flattened && info.columns && n > 0) {
    return Eigen::Map<const Eigen::MatrixXd>(values.data(), n, static_cast<Eigen::Index>(info.columns(dof)));
  }
  throw std::invalid_argument(info.name + ": not a matrix shape");
}

Eigen::VectorXd values_from_matrix(const FieldInfo& info, const Eigen::MatrixXd& m) {
  if (info.shape == Shape::diagonal) return m.diagonal();
  return Eigen::Map<const Eigen::VectorXd>(m.data(), m.size());
}

}  // namespace ntvarm::config
