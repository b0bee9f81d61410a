#include "ntvarm/node/config_archives.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace ntvarm {

using config::FieldInfo;
using config::Shape;

// ---- reading ----

YamlReadArchive::YamlReadArchive(const YAML::Node& map, const YamlFields& fields, std::string where,
                                 std::size_t dof)
    : fields_(fields), dof_(dof) {
  if (map.IsDefined() && !map.IsNull() && !map.IsMap()) fields.fail(map, where, "expected a mapping");
  levels_.push_back({map, std::move(where), {}, false, 0});
}

std::string YamlReadArchive::key(const FieldInfo& info) const {
  const Level& l = levels_.back();
  if (l.positional) return l.where;
  return l.where.empty() ? info.name : l.where + "." + info.name;
}

YAML::Node YamlReadArchive::take(const FieldInfo& info) {
  Level& l = levels_.back();
  if (l.positional) {
    if (l.map.IsScalar()) return l.next++ == 0 ? l.map : YAML::Node();
    return l.next < l.map.size() ? l.map[l.next++] : YAML::Node();
  }
  l.visited.insert(info.name);
  if (!l.map.IsDefined() || l.map.IsNull()) {
    if (info.required) fields_.fail(l.map, key(info), "missing");
    return YAML::Node();
  }
  YAML::Node node = l.map[info.name];
  if (!node && info.required) fields_.fail(l.map, key(info), "missing");
  return node;
}

double YamlReadArchive::scalar_number(const YAML::Node& node, const FieldInfo& info,
                                      const std::string& k) const {
  if (!node.IsScalar()) fields_.fail(node, k, "expected a number");
  double v = 0.0;
  if (!YAML::convert<double>::decode(node, v))
    fields_.fail(node, k, "'" + node.Scalar() + "' is not a number");
  if (const auto e = config::range_error(info, v)) fields_.fail(node, k, *e);
  return v;
}

void YamlReadArchive::number(const FieldInfo& info, double& value) {
  const YAML::Node node = take(info);
  if (node) value = scalar_number(node, info, key(info));
}

void YamlReadArchive::flag(const FieldInfo& info, bool& value) {
  const YAML::Node node = take(info);
  if (node) value = fields_.boolean(node, key(info));
}

void YamlReadArchive::count(const FieldInfo& info, std::uint64_t& value) {
  const YAML::Node node = take(info);
  if (!node) return;
  const std::string k = key(info);
  const double v = scalar_number(node, info, k);
  if (v < 0.0 || v != std::floor(v)) fields_.fail(node, k, "expected a non-negative whole number");
  value = static_cast<std::uint64_t>(v);
}

void YamlReadArchive::integer(const FieldInfo& info, std::int64_t& value) {
  const YAML::Node node = take(info);
  if (!node) return;
  const std::string k = key(info);
  const double v = scalar_number(node, info, k);
  if (v != std::floor(v)) fields_.fail(node, k, "expected a whole number");
  value = static_cast<std::int64_t>(v);
}

void YamlReadArchive::text(const FieldInfo& info, std::string& value) {
  const YAML::Node node = take(info);
  if (!node) return;
  const std::string k = key(info);
  const std::string v = fields_.text(node, k);
  if (const auto e = config::choice_error(info, v)) fields_.fail(node, k, *e);
  value = v;
}

void YamlReadArchive::numbers(const FieldInfo& info, Eigen::VectorXd& value) {
  const YAML::Node node = take(info);
  if (!node) return;
  const std::string k = key(info);
  std::vector<double> v;
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      v.push_back(scalar_number(node[i], info, k + "[" + std::to_string(i) + "]"));
  } else if (node.IsScalar()) {
    v.push_back(scalar_number(node, info, k));
  } else {
    fields_.fail(node, k, "expected a number or a list of numbers");
  }
  if (!config::size_allowed(info, v.size(), dof_)) {
    fields_.fail(node, k,
                 "expected " + config::shape_text(info) + " values" +
                     (dof_ ? " (n = " + std::to_string(dof_) + ")" : "") + ", got " +
                     std::to_string(v.size()));
  }
  value = Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

void YamlReadArchive::matrix(const FieldInfo& info, Eigen::MatrixXd& value) {
  Eigen::VectorXd v;
  numbers(info, v);
  if (v.size() == 0) return;
  const std::size_t n = dof_ ? dof_ : static_cast<std::size_t>(v.size());
  value = config::matrix_from_values(info, v, n);
}

void YamlReadArchive::indices(const FieldInfo& info, std::vector<std::size_t>& value) {
  const YAML::Node node = take(info);
  if (!node) return;
  const std::string k = key(info);
  value.clear();
  const auto one = [&](const YAML::Node& n, const std::string& at) {
    const std::uint64_t i = fields_.count(n, at);
    if (const auto e = config::range_error(info, static_cast<double>(i))) fields_.fail(n, at, *e);
    value.push_back(static_cast<std::size_t>(i));
  };
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) one(node[i], k + "[" + std::to_string(i) + "]");
  } else {
    one(node, k);
  }
}

void YamlReadArchive::texts(const FieldInfo& info, std::vector<std::string>& value) {
  const YAML::Node node = take(info);
  if (!node) return;
  const std::string k = key(info);
  const auto one = [&](const YAML::Node& n, const std::string& at) {
    const std::string v = fields_.text(n, at);
    if (const auto e = config::choice_error(info, v)) fields_.fail(n, at, *e);
    return v;
  };
  value.clear();
  if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      value.push_back(one(node[i], k + "[" + std::to_string(i) + "]"));
  } else if (node.IsScalar()) {
    value.push_back(one(node, k));
  } else {
    fields_.fail(node, k, "expected a name or a list of names");
  }
}

void YamlReadArchive::external(const FieldInfo& info, const config::External&) { (void)take(info); }

YamlReadArchive::StructStart YamlReadArchive::begin_struct(const FieldInfo& info) {
  if (levels_.back().positional) fields_.fail(levels_.back().map, key(info), "cannot nest in a list");
  const YAML::Node node = take(info);
  if (!node) return StructStart::skip;
  const std::string k = key(info);
  if (node.IsMap()) {
    levels_.push_back({node, k, {}, false, 0});
    return StructStart::keep;
  }
  if (node.IsScalar() || node.IsSequence()) {
    levels_.push_back({node, k, {}, true, 0});
    return StructStart::from_default;
  }
  fields_.fail(node, k, "expected a mapping or a list of numbers (" + info.positional + ")");
}

void YamlReadArchive::end_struct(const FieldInfo& info) {
  const Level l = levels_.back();
  levels_.pop_back();
  if (l.positional) {
    const std::size_t given = l.map.IsScalar() ? 1 : l.map.size();
    if (l.next < given)
      fields_.fail(l.map, l.where,
                   "expected at most " + std::to_string(l.next) + " values (" + info.positional + "), got " +
                       std::to_string(given));
  } else {
    check_level(l);
  }
}

void YamlReadArchive::check_level(const Level& l) const {
  if (!l.map.IsDefined() || l.map.IsNull()) return;
  fields_.only_keys(l.map, l.where, l.visited);
}

void YamlReadArchive::finish() const { check_level(levels_.front()); }

// ---- writing ----

YamlWriteArchive::YamlWriteArchive() { levels_.push_back(YAML::Node(YAML::NodeType::Map)); }

namespace {
// The shortest text that reads back as the same double, so a file the launcher writes gives the node exactly
// the scenario's numbers.
YAML::Node number_node(double v) {
  if (std::isinf(v)) return YAML::Node(v > 0 ? ".inf" : "-.inf");
  return YAML::Node(config::number_text(v));
}
YAML::Node flow_sequence() {
  YAML::Node n(YAML::NodeType::Sequence);
  n.SetStyle(YAML::EmitterStyle::Flow);
  return n;
}
}  // namespace

void YamlWriteArchive::number(const FieldInfo& info, double& value) {
  levels_.back()[info.name] = number_node(value);
}
void YamlWriteArchive::flag(const FieldInfo& info, bool& value) { levels_.back()[info.name] = value; }
void YamlWriteArchive::count(const FieldInfo& info, std::uint64_t& value) {
  levels_.back()[info.name] = value;
}
void YamlWriteArchive::integer(const FieldInfo& info, std::int64_t& value) {
  levels_.back()[info.name] = value;
}
void YamlWriteArchive::text(const FieldInfo& info, std::string& value) { levels_.back()[info.name] = value; }
void YamlWriteArchive::numbers(const FieldInfo& info, Eigen::VectorXd& value) {
  if (value.size() == 0) return;
  YAML::Node list = flow_sequence();
  for (double v : value) list.push_back(number_node(v));
  levels_.back()[info.name] = list;
}
void YamlWriteArchive::matrix(const FieldInfo& info, Eigen::MatrixXd& value) {
  if (value.size() == 0) return;
  Eigen::VectorXd v = config::values_from_matrix(info, value);
  numbers(info, v);
}
void YamlWriteArchive::indices(const FieldInfo& info, std::vector<std::size_t>& value) {
  if (value.empty()) return;
  YAML::Node list = flow_sequence();
  for (std::size_t v : value) list.push_back(v);
  levels_.back()[info.name] = list;
}
void YamlWriteArchive::texts(const FieldInfo& info, std::vector<std::string>& value) {
  if (value.empty()) return;
  YAML::Node list = flow_sequence();
  for (const auto& v : value) list.push_back(v);
  levels_.back()[info.name] = list;
}
void YamlWriteArchive::external(const FieldInfo&, const config::External&) {}
YamlWriteArchive::StructStart YamlWriteArchive::begin_struct(const FieldInfo&) {
  levels_.push_back(YAML::Node(YAML::NodeType::Map));
  levels_.back().SetStyle(YAML::EmitterStyle::Flow);
  return StructStart::keep;
}
void YamlWriteArchive::end_struct(const FieldInfo& info) {
  const YAML::Node done = levels_.back();
  levels_.pop_back();
  levels_.back()[info.name] = done;
}

// ---- describing ----

namespace {
std::string list_text(const Eigen::VectorXd& v) {
  if (v.size() == 0) return "[]";
  std::string out = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) out += (i ? ", " : "") + config::number_text(v(i));
  return out + "]";
}
std::string range_or_choices(const FieldInfo& info) {
  if (!info.choices.empty()) {
    std::string out;
    for (const auto& c : info.choices) out += (out.empty() ? "" : " | ") + c;
    return out;
  }
  return config::range_text(info);
}
}  // namespace

void DescribeArchive::add(const FieldInfo& info, std::string type, std::string value) {
  std::string name;
  for (const auto& p : prefix_) name += p + ".";
  name += info.name;
  std::string range = range_or_choices(info);
  if (info.required) type += ", required";
  rows_.push_back({name, std::move(type), std::move(value), info.unit, std::move(range), info.doc});
}

void DescribeArchive::number(const FieldInfo& info, double& value) {
  add(info, "number", config::number_text(value));
}
void DescribeArchive::flag(const FieldInfo& info, bool& value) {
  add(info, "bool", value ? "true" : "false");
}
void DescribeArchive::count(const FieldInfo& info, std::uint64_t& value) {
  FieldInfo shown = info;
  if (shown.max && *shown.max >= 1.8e19) shown.max.reset();  // the type's own limit says nothing
  if (shown.max && *shown.max == 4294967295.0) shown.max.reset();
  add(shown, "integer >= 0", std::to_string(value));
}
void DescribeArchive::integer(const FieldInfo& info, std::int64_t& value) {
  FieldInfo shown = info;
  if (shown.max && *shown.max >= 2147483647.0) shown.max.reset();
  if (shown.min && *shown.min <= -2147483648.0) shown.min.reset();
  add(shown, "integer", std::to_string(value));
}
void DescribeArchive::text(const FieldInfo& info, std::string& value) {
  add(info, info.choices.empty() ? "text" : "name", value.empty() ? "\"\"" : value);
}
void DescribeArchive::numbers(const FieldInfo& info, Eigen::VectorXd& value) {
  add(info, "numbers (" + config::shape_text(info) + ")", list_text(value));
}
void DescribeArchive::matrix(const FieldInfo& info, Eigen::MatrixXd& value) {
  add(info, "matrix (" + config::shape_text(info) + ")",
      value.size() == 0 ? "[]" : list_text(config::values_from_matrix(info, value)));
}
void DescribeArchive::indices(const FieldInfo& info, std::vector<std::size_t>& value) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(value.size()));
  for (std::size_t i = 0; i < value.size(); ++i)
    v(static_cast<Eigen::Index>(i)) = static_cast<double>(value[i]);
  add(info, "indices", list_text(v));
}
void DescribeArchive::texts(const FieldInfo& info, std::vector<std::string>& value) {
  std::string out = "[";
  for (std::size_t i = 0; i < value.size(); ++i) out += (i ? ", " : "") + value[i];
  add(info, "names", out + "]");
}
void DescribeArchive::external(const FieldInfo& info, const config::External& value) {
  add(info, value.type, value.value);
}
DescribeArchive::StructStart DescribeArchive::begin_struct(const FieldInfo& info) {
  add(info, "number or [" + info.positional + "] or mapping", "");
  prefix_.push_back(info.name);
  return StructStart::keep;
}
void DescribeArchive::end_struct(const FieldInfo&) { prefix_.pop_back(); }

std::string format_rows_text(const std::vector<FieldRow>& rows) {
  const std::vector<std::string> heads{"field", "type", "default", "unit", "range", "description"};
  std::vector<std::size_t> width(heads.size());
  const auto cells = [](const FieldRow& r) {
    return std::vector<std::string>{r.name, r.type, r.default_value, r.unit, r.range, r.doc};
  };
  for (std::size_t i = 0; i < heads.size(); ++i) width[i] = heads[i].size();
  for (const auto& r : rows) {
    const auto c = cells(r);
    for (std::size_t i = 0; i + 1 < c.size(); ++i) width[i] = std::max(width[i], c[i].size());
  }
  std::ostringstream out;
  const auto line = [&](const std::vector<std::string>& c) {
    for (std::size_t i = 0; i < c.size(); ++i) {
      out << c[i];
      if (i + 1 < c.size()) out << std::string(width[i] - c[i].size() + 2, ' ');
    }
    out << "\n";
  };
  line(heads);
  for (const auto& r : rows) line(cells(r));
  return out.str();
}

std::string format_rows_markdown(const std::vector<FieldRow>& rows) {
  const auto cell = [](std::string s) {
    std::string out;
    for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
    return out;
  };
  std::ostringstream out;
  out << "| field | type | default | unit | range | description |\n| --- | --- | --- | --- | --- | --- |\n";
  for (const auto& r : rows) {
    out << "| `" << r.name << "` | " << cell(r.type) << " | " << cell(r.default_value) << " | "
        << cell(r.unit) << " | " << cell(r.range) << " | " << cell(r.doc) << " |\n";
  }
  return out.str();
}

}  // namespace ntvarm
