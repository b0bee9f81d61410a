// One declaration per configuration, in the style of Drake's Serialize(Archive*): a config struct visits each
// of its fields once, with its name, documentation, unit, allowed range or choices and shape; its default is
// the struct's initial value.
//
//   struct PdGravityParams {
//     Eigen::VectorXd kp = Eigen::VectorXd::Constant(1, 400.0);
//     template <class Archive>
//     void Serialize(Archive* a) {
//       a->Visit(NTVARM_FIELD(kp).doc("position gain").unit("N
//       m/rad").shape(Shape::one_or_per_joint).positive());
//     }
//   };
//
// An archive is a FieldVisitor: it reads the fields from a source (a YAML mapping, a key -> values map),
// writes them out, or describes them. The core defines the mechanism and the format-free ParamMapReader
// (param_map.hpp); the YAML and describe archives live outside the core (node_common), so the core knows no
// file format.
//
// Field types: double, bool, unsigned and signed integers, std::string, enums (by name, through an
// `enum_names(E)` found by argument-dependent lookup), Eigen vectors (dynamic or fixed size) and
// std::vector<double>, Eigen::MatrixXd (a diagonal or a flattened matrix, by shape), std::vector<std::size_t>
// (indices), std::vector<std::string>, and nested structs that have a Serialize of their own.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace ntvarm::config {

/// How many values a vector or matrix field holds, given the robot's number of joints n.
enum class Shape {
  scalar,                // not a vector
  any,                   // any length, including none
  one_or_per_joint,      // 1 (every joint) or n
  per_joint,             // n
  per_parameter,         // 10 n (the inertial parameters of every link)
  one_or_per_parameter,  // 1 or 10 n
  fixed,                 // FieldInfo::fixed_size
  diagonal,              // a matrix given by its diagonal: 1 value (times I) or n
  flattened,             // a matrix n x columns(n), given column-major as n * columns(n) values
};

struct FieldInfo {
  std::string name;
  std::string doc;
  std::string unit;
  std::optional<double> min, max;  // for numbers, every element of a vector, and indices
  bool min_open = false, max_open = false;
  bool allow_infinite = false;       // .inf is a valid value (e.g. "off")
  std::vector<std::string> choices;  // for text and enums: the allowed values (empty: any text)
  Shape shape = Shape::scalar;
  std::size_t fixed_size = 0;                         // Shape::fixed
  std::size_t (*columns)(std::size_t dof) = nullptr;  // Shape::flattened
  std::string columns_text;                           // Shape::flattened, e.g. "n + n^2 + 1"
  bool required = false;                              // must be given
  std::string positional;  // nested struct: the fields a list of numbers gives in order (set by the visitor)
};

/// "1 or n", "n", "10 n", "3", "n x (n + n^2 + 1)", "any" (empty for a scalar).
std::string shape_text(const FieldInfo& info);
/// Whether a vector of `size` values fits the shape for a robot with `dof` joints (dof 0: not known yet, any
/// dof-dependent size passes).
bool size_allowed(const FieldInfo& info, std::size_t size, std::size_t dof);
/// "> 0", "[0, 1)", ">= 0" (empty when unbounded).
std::string range_text(const FieldInfo& info);
/// Why `value` is out of range or not finite ("must be > 0"), or nothing.
std::optional<std::string> range_error(const FieldInfo& info, double value);
/// Why `value` is not one of the choices ("expected a, b or c"), or nothing.
std::optional<std::string> choice_error(const FieldInfo& info, const std::string& value);
/// The matrix a Shape::diagonal or Shape::flattened field's values give (sizes checked by size_allowed).
Eigen::MatrixXd matrix_from_values(const FieldInfo& info, const Eigen::VectorXd& values, std::size_t dof);
/// The values that give back `m` (diagonal: the diagonal; flattened: column-major).
Eigen::VectorXd values_from_matrix(const FieldInfo& info, const Eigen::MatrixXd& m);
/// A number as it is written in configuration files and tables: shortest round-trip form, "inf", "-inf".
std::string number_text(double v);

template <class T>
struct Field {
  T* value;
  FieldInfo info;

  Field& doc(std::string text) { return info.doc = std::move(text), *this; }
  Field& unit(std::string text) { return info.unit = std::move(text), *this; }
  Field& min(double v, bool open = false) { return info.min = v, info.min_open = open, *this; }
  Field& max(double v, bool open = false) { return info.max = v, info.max_open = open, *this; }
  Field& positive() { return min(0.0, true); }
  Field& non_negative() { return min(0.0); }
  Field& allow_infinite() { return info.allow_infinite = true, *this; }
  Field& choices(std::vector<std::string> names) { return info.choices = std::move(names), *this; }
  Field& shape(Shape s) { return info.shape = s, *this; }
  Field& fixed(std::size_t n) { return info.shape = Shape::fixed, info.fixed_size = n, *this; }
  Field& flattened(std::size_t (*cols)(std::size_t), std::string text) {
    info.shape = Shape::flattened, info.columns = cols, info.columns_text = std::move(text);
    return *this;
  }
  Field& required() { return info.required = true, *this; }
};

template <class T>
Field<T> field(const char* name, T* value) {
  Field<T> f{value, {}};
  f.info.name = name;
  return f;
}

/// `a->Visit(NTVARM_FIELD(kp).doc(...))` declares the member kp under its own name.
#define NTVARM_FIELD(member) ::ntvarm::config::field(#member, &member)

/// A field that the archives name and document but do not read or write: its owner parses it (a list of
/// typed entries, a variant). Reading archives accept its key; the description shows `type` and `value`.
struct External {
  std::string type;
  std::string value;  // the default, as text
};

class FieldVisitor;

template <class T>
concept Serializable = requires(T& t, FieldVisitor* v) {
  t.Serialize(v);
};

/// "steady, transient, time_constant" for a nested struct (its fields in declaration order).
template <class T>
std::string field_names_of(const T& value);

template <class E>
concept NamedEnum = std::is_enum_v<E> && requires(E e) {
  enum_names(e);
};

/// The base of every archive. Visit() turns each field type into one of the virtual calls below.
class FieldVisitor {
 public:
  virtual ~FieldVisitor() = default;

  template <class T>
  void Visit(const Field<T>& f);

  /// What a nested struct's visit starts from.
  enum class StructStart {
    skip,          // the source does not give it: leave it as it is
    keep,          // visit its fields, starting from its current value
    from_default,  // reset it to a default-constructed value, then visit its fields
  };

 protected:
  virtual void number(const FieldInfo& info, double& value) = 0;
  virtual void flag(const FieldInfo& info, bool& value) = 0;
  virtual void count(const FieldInfo& info, std::uint64_t& value) = 0;
  virtual void integer(const FieldInfo& info, std::int64_t& value) = 0;
  virtual void text(const FieldInfo& info, std::string& value) = 0;
  virtual void numbers(const FieldInfo& info, Eigen::VectorXd& value) = 0;
  virtual void matrix(const FieldInfo& info, Eigen::MatrixXd& value) = 0;
  virtual void indices(const FieldInfo& info, std::vector<std::size_t>& value) = 0;
  virtual void texts(const FieldInfo& info, std::vector<std::string>& value) = 0;
  virtual void external(const FieldInfo& info, const External& value) = 0;
  virtual StructStart begin_struct(const FieldInfo& info) = 0;
  virtual void end_struct(const FieldInfo& info) = 0;
};

namespace detail {
template <class T>
struct is_eigen_vector : std::false_type {};
template <int Rows>
struct is_eigen_vector<Eigen::Matrix<double, Rows, 1>> : std::true_type {};
template <class T>
std::string enum_name(T value) {
  for (const auto& [e, name] : enum_names(value)) {
    if (e == value) return name;
  }
  throw std::invalid_argument("an enum value without a name");
}

// An integer type's largest value as a field's limit. A 64-bit one has no double: it rounds up to 2^64
// (2^63), which the type cannot hold, so that limit is open.
template <class T>
void type_max(FieldInfo& info, T largest) {
  info.max = static_cast<double>(largest);
  info.max_open = std::numeric_limits<T>::digits > std::numeric_limits<double>::digits;
}
}  // namespace detail

template <class T>
void FieldVisitor::Visit(const Field<T>& f) {
  T& v = *f.value;
  if constexpr (std::is_same_v<T, double>) {
    number(f.info, v);
  } else if constexpr (std::is_same_v<T, bool>) {
    flag(f.info, v);
  } else if constexpr (NamedEnum<T>) {
    FieldInfo info = f.info;
    info.choices.clear();
    for (const auto& [e, name] : enum_names(v)) info.choices.push_back(name);
    std::string name = detail::enum_name(v);
    text(info, name);
    for (const auto& [e, n] : enum_names(v)) {
      if (name == n) v = e;
    }
  } else if constexpr (std::is_integral_v<T> && std::is_unsigned_v<T>) {
    FieldInfo info = f.info;
    if (!info.max) detail::type_max(info, std::numeric_limits<T>::max());
    std::uint64_t x = v;
    count(info, x);
    v = static_cast<T>(x);
  } else if constexpr (std::is_integral_v<T> && std::is_signed_v<T>) {
    FieldInfo info = f.info;
    if (!info.max) detail::type_max(info, std::numeric_limits<T>::max());
    if (!info.min) info.min = static_cast<double>(std::numeric_limits<T>::min());
    std::int64_t x = v;
    integer(info, x);
    v = static_cast<T>(x);
  } else if constexpr (std::is_same_v<T, std::string>) {
    text(f.info, v);
  } else if constexpr (std::is_same_v<T, Eigen::VectorXd>) {
    FieldInfo info = f.info;
    if (info.shape == Shape::scalar) info.shape = Shape::any;
    numbers(info, v);
  } else if constexpr (detail::is_eigen_vector<T>::value) {
    FieldInfo info = f.info;
    info.shape = Shape::fixed;
    info.fixed_size = static_cast<std::size_t>(T::RowsAtCompileTime);
    Eigen::VectorXd x = v;
    numbers(info, x);
    v = x;
  } else if constexpr (std::is_same_v<T, std::vector<double>>) {
    FieldInfo info = f.info;
    if (info.shape == Shape::scalar) info.shape = Shape::any;
    Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
    numbers(info, x);
    v.assign(x.data(), x.data() + x.size());
  } else if constexpr (std::is_same_v<T, Eigen::MatrixXd>) {
    matrix(f.info, v);
  } else if constexpr (std::is_same_v<T, std::vector<std::size_t>>) {
    indices(f.info, v);
  } else if constexpr (std::is_same_v<T, std::vector<std::string>>) {
    texts(f.info, v);
  } else if constexpr (std::is_same_v<T, External>) {
    external(f.info, v);
  } else if constexpr (Serializable<T>) {
    FieldInfo info = f.info;
    info.positional = field_names_of(v);
    const StructStart start = begin_struct(info);
    if (start == StructStart::skip) return;
    if (start == StructStart::from_default) v = T{};
    v.Serialize(this);
    end_struct(info);
  } else {
    static_assert(sizeof(T) == 0, "no archive support for this field type");
  }
}

/// Collects field names only (for the positional form of a nested struct).
class FieldNames final : public FieldVisitor {
 public:
  std::vector<std::string> names;

  /// The top-level field names of a declared struct.
  template <class T>
  static std::vector<std::string> of(T value) {
    FieldNames n;
    value.Serialize(&n);
    return n.names;
  }

 protected:
  void number(const FieldInfo& i, double&) override { add(i); }
  void flag(const FieldInfo& i, bool&) override { add(i); }
  void count(const FieldInfo& i, std::uint64_t&) override { add(i); }
  void integer(const FieldInfo& i, std::int64_t&) override { add(i); }
  void text(const FieldInfo& i, std::string&) override { add(i); }
  void numbers(const FieldInfo& i, Eigen::VectorXd&) override { add(i); }
  void matrix(const FieldInfo& i, Eigen::MatrixXd&) override { add(i); }
  void indices(const FieldInfo& i, std::vector<std::size_t>&) override { add(i); }
  void texts(const FieldInfo& i, std::vector<std::string>&) override { add(i); }
  void external(const FieldInfo& i, const External&) override { add(i); }
  StructStart begin_struct(const FieldInfo& i) override {
    add(i);
    return StructStart::skip;
  }
  void end_struct(const FieldInfo&) override {}

 private:
  void add(const FieldInfo& i) { names.push_back(i.name); }
};

template <class T>
std::string field_names_of(const T& value) {
  T copy = value;
  FieldNames names;
  copy.Serialize(&names);
  std::string out;
  for (const auto& n : names.names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace ntvarm::config
