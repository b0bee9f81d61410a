// The archives of declared configuration structs (ntvarm/config/field.hpp) that need a file format or
// produce text: strict YAML reading with "file:line: key: what" errors, YAML dumping, and a description
// table (`ntv describe`, docs/*.md).
#pragma once

#include <yaml-cpp/yaml.h>

#include <set>
#include <string>
#include <vector>

#include "ntvarm/config/field.hpp"
#include "ntvarm/node/yaml_fields.hpp"

// The FieldVisitor methods every archive below defines out of line, declared once.
#define NTVARM_ARCHIVE_OVERRIDES                                                         \
  void number(const config::FieldInfo& info, double& value) override;                    \
  void flag(const config::FieldInfo& info, bool& value) override;                        \
  void count(const config::FieldInfo& info, std::uint64_t& value) override;              \
  void integer(const config::FieldInfo& info, std::int64_t& value) override;             \
  void text(const config::FieldInfo& info, std::string& value) override;                 \
  void numbers(const config::FieldInfo& info, Eigen::VectorXd& value) override;          \
  void matrix(const config::FieldInfo& info, Eigen::MatrixXd& value) override;           \
  void indices(const config::FieldInfo& info, std::vector<std::size_t>& value) override; \
  void texts(const config::FieldInfo& info, std::vector<std::string>& value) override;   \
  void external(const config::FieldInfo& info, const config::External& value) override;  \
  StructStart begin_struct(const config::FieldInfo& info) override;                      \
  void end_struct(const config::FieldInfo& info) override;

namespace ntvarm {

/// Reads the fields of a struct from a YAML mapping. A field not given keeps its value; a key that no field
/// declares, a wrong type, size, range or choice is a YamlError at the offending node's line.
class YamlReadArchive final : public config::FieldVisitor {
 public:
  /// `where` is the key path of `map` in messages ("" for a file's top level); `dof` checks joint-sized
  /// fields (0: not checked).
  YamlReadArchive(const YAML::Node& map, const YamlFields& fields, std::string where, std::size_t dof = 0);

  /// Fails on a key of the mapping that no visited field declared (call after Serialize).
  void finish() const;

 protected:
  NTVARM_ARCHIVE_OVERRIDES

 private:
  struct Level {
    YAML::Node map;
    std::string where;
    std::set<std::string> visited;
    bool positional = false;  // a nested struct given as a list of numbers
    std::size_t next = 0;
  };
  /// The node of a field (undefined when not given), or the next positional value.
  YAML::Node take(const config::FieldInfo& info);
  std::string key(const config::FieldInfo& info) const;
  double scalar_number(const YAML::Node& node, const config::FieldInfo& info, const std::string& key) const;
  void check_level(const Level& level) const;

  YamlFields fields_;
  std::size_t dof_;
  std::vector<Level> levels_;
};

/// Writes the fields of a struct as a YAML mapping (empty vectors and matrices are left out: they mean
/// "the default" in every declaration).
class YamlWriteArchive final : public config::FieldVisitor {
 public:
  YamlWriteArchive();
  const YAML::Node& node() const { return levels_.front(); }

 protected:
  NTVARM_ARCHIVE_OVERRIDES

 private:
  std::vector<YAML::Node> levels_;
};

/// One row of a description: a field with its type, default (the struct's value when described), unit,
/// allowed range or choices, and documentation. A nested struct's fields are rows "outer.inner".
struct FieldRow {
  std::string name, type, default_value, unit, range, doc;
};

class DescribeArchive final : public config::FieldVisitor {
 public:
  const std::vector<FieldRow>& rows() const { return rows_; }

 protected:
  NTVARM_ARCHIVE_OVERRIDES

 private:
  void add(const config::FieldInfo& info, std::string type, std::string value);
  std::vector<std::string> prefix_;
  std::vector<FieldRow> rows_;
};

/// The rows as an aligned plain-text table, or as a Markdown table.
std::string format_rows_text(const std::vector<FieldRow>& rows);
std::string format_rows_markdown(const std::vector<FieldRow>& rows);

/// Reads a declared struct from `map` (see YamlReadArchive), including the unknown-key check.
template <class T>
void read_yaml(const YAML::Node& map, const YamlFields& fields, const std::string& where, T& value,
               std::size_t dof = 0) {
  YamlReadArchive archive(map, fields, where, dof);
  value.Serialize(&archive);
  archive.finish();
}

/// Reads a list of declared structs (an External field's value): each item as read_yaml reads a mapping,
/// its keys reported as `where[i].key`. An absent or null list gives none.
template <class T>
std::vector<T> read_yaml_list(const YAML::Node& list, const YamlFields& fields, const std::string& where,
                              std::size_t dof = 0) {
  std::vector<T> out;
  if (!list.IsDefined() || list.IsNull()) return out;
  if (!list.IsSequence()) fields.fail(list, where, "expected a list");
  for (std::size_t i = 0; i < list.size(); ++i) {
    T item;
    const std::string at = where + "[" + std::to_string(i) + "]";
    if (!list[i].IsMap()) fields.fail(list[i], at, "expected a mapping");
    read_yaml(list[i], fields, at, item, dof);
    out.push_back(std::move(item));
  }
  return out;
}

/// The list form of read_yaml_list for writing.
template <class T>
YAML::Node write_yaml_list(const std::vector<T>& items);

template <class T>
YAML::Node write_yaml(const T& value) {
  T copy = value;
  YamlWriteArchive archive;
  copy.Serialize(&archive);
  return archive.node();
}

template <class T>
YAML::Node write_yaml_list(const std::vector<T>& items) {
  YAML::Node list(YAML::NodeType::Sequence);
  for (const T& item : items) {
    YAML::Node node = write_yaml(item);
    node.SetStyle(YAML::EmitterStyle::Flow);
    list.push_back(node);
  }
  return list;
}

template <class T>
std::vector<FieldRow> describe(const T& value) {
  T copy = value;
  DescribeArchive archive;
  copy.Serialize(&archive);
  return archive.rows();
}

}  // namespace ntvarm
