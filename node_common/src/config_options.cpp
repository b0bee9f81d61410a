#include "ntvarm/node/config_options.hpp"

namespace ntvarm {

using config::FieldInfo;

std::string ConfigOptions::Adder::flag_name(const FieldInfo& i) const {
  std::string name = "--";
  for (const auto& p : prefix_) name += p + "-";
  name += i.name;
  for (std::size_t k = 2; k < name.size(); ++k) {
    if (name[k] == '_') name[k] = '-';
  }
  return name;
}

std::string ConfigOptions::Adder::help(const FieldInfo& field, const std::string& default_text) const {
  FieldInfo i = field;
  if (i.max && *i.max >= 2147483647.0) i.max.reset();  // an integer type's own limits say nothing
  if (i.min && *i.min <= -2147483648.0) i.min.reset();
  std::string out = i.doc;
  if (!i.unit.empty()) out += " [" + i.unit + "]";
  std::string range = config::range_text(i);
  if (!i.choices.empty()) {
    range.clear();
    for (const auto& c : i.choices) range += (range.empty() ? "" : " | ") + c;
  }
  if (!range.empty()) out += " (" + range + ")";
  if (!default_text.empty()) out += "; default " + default_text;
  return out;
}

ConfigOptions::Entry* ConfigOptions::Adder::entry(const FieldInfo& i, Kind kind) {
  if (app_.get_option_no_throw(flag_name(i)) != nullptr) return nullptr;
  Entry& e = entries_.emplace_back();
  e.path = prefix_;
  e.path.push_back(i.name);
  e.kind = kind;
  return &e;
}

void ConfigOptions::Adder::add(const FieldInfo& i, Kind kind, const std::string& default_text) {
  Entry* e = entry(i, kind);
  if (!e) return;
  e->option = app_.add_option(flag_name(i), e->values, help(i, default_text));
  if (kind == Kind::list) {
    e->option->delimiter(',')->type_name("A,B,...");
  } else {
    e->option->expected(1)->type_name(i.choices.empty() ? "VALUE" : "NAME");
  }
}

void ConfigOptions::Adder::add_flag(const FieldInfo& i, bool value) {
  Entry* e = entry(i, Kind::flag);
  if (!e) return;
  const std::string name = flag_name(i);
  e->option = app_.add_flag(name, e->on, help(i, value ? "true" : "false"));
  if (value) e->negation = app_.add_flag("--no-" + name.substr(2), e->off, "turn " + name + " off");
}

namespace {
std::string list_text(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : ",") + s;
  return out.empty() ? "none" : out;
}
}  // namespace

void ConfigOptions::Adder::numbers(const FieldInfo& i, Eigen::VectorXd& v) {
  std::vector<std::string> text;
  for (double x : v) text.push_back(config::number_text(x));
  add(i, Kind::list, list_text(text));
}

void ConfigOptions::Adder::indices(const FieldInfo& i, std::vector<std::size_t>& v) {
  std::vector<std::string> text;
  for (std::size_t x : v) text.push_back(std::to_string(x));
  add(i, Kind::list, list_text(text));
}

void ConfigOptions::Adder::texts(const FieldInfo& i, std::vector<std::string>& v) {
  add(i, Kind::list, list_text(v));
}

YAML::Node ConfigOptions::given() const {
  YAML::Node root(YAML::NodeType::Map);
  for (const Entry& e : entries_) {
    const bool set = e.option->count() > 0 || (e.negation && e.negation->count() > 0);
    if (!set) continue;
    YAML::Node value;
    switch (e.kind) {
      case Kind::flag:
        value = YAML::Node(e.negation && e.negation->count() > 0 ? "false" : "true");
        break;
      case Kind::scalar:
        value = YAML::Node(e.values.back());
        break;
      case Kind::list:
        value = YAML::Node(YAML::NodeType::Sequence);
        for (const auto& v : e.values) value.push_back(v);
        break;
    }
    // yaml-cpp's operator[] on a copy aliases the same node, so walking down builds the nested mapping.
    YAML::Node at = root;
    for (std::size_t k = 0; k + 1 < e.path.size(); ++k) {
      if (!at[e.path[k]]) at[e.path[k]] = YAML::Node(YAML::NodeType::Map);
      at.reset(at[e.path[k]]);
    }
    at[e.path.back()] = value;
  }
  return root;
}

}  // namespace ntvarm
