// Command-line options generated from a declared configuration struct (ntvarm/config/field.hpp), so that a
// node's flags and its configuration file are one declaration: every field becomes --field-name (a nested
// struct's fields --outer-inner), its help built from the field's doc, unit, range and default; a bool field
// is a flag (and --no-field-name when it defaults to true). What is given is collected as YAML and read by
// the same strict reader as the file, so a flag and a key are checked alike. A field whose option the app
// already has (the common --name) is left to that option; External fields have no flag.
#pragma once

#include <yaml-cpp/yaml.h>

#include <CLI/CLI.hpp>
#include <deque>
#include <string>
#include <vector>

#include "ntvarm/config/field.hpp"
#include "ntvarm/node/config_archives.hpp"

namespace ntvarm {

class ConfigOptions {
 public:
  template <class T>
  ConfigOptions(CLI::App& app, const T& defaults) {
    T copy = defaults;
    Adder adder(app, entries_);
    copy.Serialize(&adder);
  }
  ConfigOptions(const ConfigOptions&) = delete;
  ConfigOptions& operator=(const ConfigOptions&) = delete;

  /// The options given on the command line, as the YAML mapping a file would hold.
  YAML::Node given() const;
  /// Reads the options given into `value` (over what it holds: call after reading the file). Errors name
  /// the flag: "command line: q0: expected n values, got 1".
  template <class T>
  void apply(T& value, std::size_t dof = 0) const {
    read_yaml(given(), YamlFields("command line"), "", value, dof);
  }

 private:
  enum class Kind { scalar, list, flag };
  struct Entry {
    std::vector<std::string> path;  // the key path (nested structs)
    Kind kind = Kind::scalar;
    std::vector<std::string> values;
    bool on = false, off = false;
    CLI::Option* option = nullptr;
    CLI::Option* negation = nullptr;
  };

  class Adder final : public config::FieldVisitor {
   public:
    Adder(CLI::App& app, std::deque<Entry>& entries) : app_(app), entries_(entries) {}

   protected:
    void number(const config::FieldInfo& i, double& v) override {
      add(i, Kind::scalar, config::number_text(v));
    }
    void flag(const config::FieldInfo& i, bool& v) override { add_flag(i, v); }
    void count(const config::FieldInfo& i, std::uint64_t& v) override {
      add(i, Kind::scalar, std::to_string(v));
    }
    void integer(const config::FieldInfo& i, std::int64_t& v) override {
      add(i, Kind::scalar, std::to_string(v));
    }
    void text(const config::FieldInfo& i, std::string& v) override { add(i, Kind::scalar, v); }
    void numbers(const config::FieldInfo& i, Eigen::VectorXd& v) override;
    void matrix(const config::FieldInfo& i, Eigen::MatrixXd&) override { add(i, Kind::list, ""); }
    void indices(const config::FieldInfo& i, std::vector<std::size_t>& v) override;
    void texts(const config::FieldInfo& i, std::vector<std::string>& v) override;
    void external(const config::FieldInfo&, const config::External&) override {}
    StructStart begin_struct(const config::FieldInfo& i) override {
      prefix_.push_back(i.name);
      return StructStart::keep;
    }
    void end_struct(const config::FieldInfo&) override { prefix_.pop_back(); }

   private:
    std::string flag_name(const config::FieldInfo& i) const;
    std::string help(const config::FieldInfo& i, const std::string& default_text) const;
    Entry* entry(const config::FieldInfo& i, Kind kind);
    void add(const config::FieldInfo& i, Kind kind, const std::string& default_text);
    void add_flag(const config::FieldInfo& i, bool value);

    CLI::App& app_;
    std::deque<Entry>& entries_;
    std::vector<std::string> prefix_;
  };

  std::deque<Entry> entries_;  // CLI11 keeps pointers into it
};

}  // namespace ntvarm
