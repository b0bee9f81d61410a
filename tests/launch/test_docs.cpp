// The documentation stays true to the code: the generated docs/controllers.md and docs/scenarios.md match
// the declarations, and every YAML snippet in docs/*.md and in header comments loads through the loader of
// what it shows (a scenario, a scenario section, a controller node file, a wire configuration, a sweep).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "ntvarm/controller/node_config.hpp"
#include "ntvarm/controller/node_controllers.hpp"
#include "ntvarm/launch/describe.hpp"
#include "ntvarm/launch/scenario.hpp"
#include "ntvarm/launch/scenario_settings.hpp"
#include "ntvarm/launch/sweep.hpp"
#include "ntvarm/node/config_archives.hpp"
#include "ntvarm/plant/plant_config.hpp"
#include "ntvarm/recorder/record_config.hpp"
#include "ntvarm/wire/wire_config.hpp"

namespace ntvarm::launch {
namespace {

namespace fs = std::filesystem;
const fs::path kRoot = NTVARM_SOURCE_DIR;

std::string read(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(Docs, GeneratedReferenceIsCurrent) {
  const ControllerRegistry registry = controller::node_controller_registry(false);
  EXPECT_EQ(read(kRoot / "docs/controllers.md"), controllers_document(registry))
      << "docs/controllers.md is stale: run build/bin/ntv describe --write-docs docs";
  EXPECT_EQ(read(kRoot / "docs/scenarios.md"), scenarios_document())
      << "docs/scenarios.md is stale: run build/bin/ntv describe --write-docs docs";
}

struct Snippet {
  std::string where;  // file:line
  std::string text;
};

std::vector<Snippet> markdown_snippets() {
  std::vector<Snippet> out;
  for (const auto& entry : fs::directory_iterator(kRoot / "docs")) {
    if (entry.path().extension() != ".md") continue;
    std::istringstream in(read(entry.path()));
    std::string line, text;
    int number = 0, start = 0;
    bool inside = false;
    while (std::getline(in, line)) {
      ++number;
      if (!inside && line.rfind("```yaml", 0) == 0) {
        inside = true, start = number + 1, text.clear();
      } else if (inside && line.rfind("```", 0) == 0) {
        inside = false;
        out.push_back({entry.path().filename().string() + ":" + std::to_string(start), text});
      } else if (inside) {
        text += line + "\n";
      }
    }
  }
  return out;
}

// A header comment shows YAML when, after a comment line that ends in ':' (or an empty comment line), a run
// of lines indented by at least two spaces begins with "key:".
std::vector<Snippet> header_snippets() {
  std::vector<Snippet> out;
  const std::regex key_line(R"(^//\s{2,}[A-Za-z_][A-Za-z0-9_]*:( .*)?$)");
  for (const char* dir : {"core", "controller_node", "estimator_node", "launch", "wire_node", "plant_node",
                          "recorder", "node_common", "transport", "io", "security"}) {
    if (!fs::exists(kRoot / dir)) continue;
    for (const auto& entry : fs::recursive_directory_iterator(kRoot / dir)) {
      if (entry.path().extension() != ".hpp") continue;
      std::istringstream in(read(entry.path()));
      std::vector<std::string> lines;
      for (std::string line; std::getline(in, line);) lines.push_back(line);
      for (std::size_t i = 1; i < lines.size(); ++i) {
        const std::string& before = lines[i - 1];
        const bool opens = before == "//" || (before.rfind("//", 0) == 0 && before.back() == ':');
        if (!opens || !std::regex_match(lines[i], key_line)) continue;
        std::string text;
        std::size_t j = i;
        for (; j < lines.size() && lines[j].rfind("//  ", 0) == 0; ++j) text += lines[j].substr(2) + "\n";
        out.push_back({fs::relative(entry.path(), kRoot).string() + ":" + std::to_string(i + 1), text});
        i = j;
      }
    }
  }
  return out;
}

const char* kMinimal = "robot: thesis2link\ncontroller:\n  controllers: [{type: pd_gravity}]\n";

// Loads a snippet through the loader of what it shows; returns that loader's name.
std::string load(const YAML::Node& doc, const std::string& where) {
  if (!doc.IsMap()) throw std::invalid_argument("not a mapping");
  const auto scenario_keys = config::FieldNames::of(ScenarioSettings{});
  bool fragment = true;
  for (const auto& kv : doc) {
    fragment = fragment && std::find(scenario_keys.begin(), scenario_keys.end(),
                                     kv.first.as<std::string>()) != scenario_keys.end();
  }
  if (doc["robot"] && doc["controller"]) {
    (void)parse_scenario(doc, where, (kRoot / "scenarios").string());
    return "scenario";
  }
  if (doc["controllers"]) {
    (void)controller::parse_node_config(doc, where, "");
    return "controller node";
  }
  if (doc["axes"] && doc["scenario"]) {
    // A sweep file; its base scenario is a file of the example's own folder, which a snippet does not have:
    // the sweep is checked against the test sweep's tracking scenario instead.
    YAML::Node sweep = YAML::Clone(doc);
    sweep["scenario"] = (kRoot / "tests/sweep/tracking.yaml").string();
    std::ostringstream text;
    text << sweep;
    (void)parse_sweep(text.str(), where, kRoot.string());
    return "sweep";
  }
  if (doc["relays"]) {
    wire::WireConfig c =
        wire::parse_wire_config(doc, YamlFields(where), [](wire::WireConfig& w) { w.dt = 0.001; });
    c.resolve();
    return "wire";
  }
  // An experiment file (or a part of one) has no loader from a mapping (load_experiment reads a folder):
  // parsed as YAML only.
  for (const char* key : {"claims", "conditions", "settings", "runs", "plot_options"}) {
    if (doc[key]) return "";
  }
  if (fragment) {
    YAML::Node whole = YAML::Load(kMinimal);
    for (const auto& kv : doc) {
      const std::string key = kv.first.as<std::string>();
      if (whole[key].IsMap() && kv.second.IsMap()) {
        for (const auto& inner : kv.second) whole[key][inner.first.as<std::string>()] = inner.second;
      } else {
        whole[key] = kv.second;
      }
    }
    (void)parse_scenario(whole, where, (kRoot / "scenarios").string());  // where scenario files live
    return "scenario section";
  }
  // A node's own file: every key one its configuration declares.
  const auto keys_of = [&](const std::vector<std::string>& names) {
    for (const auto& kv : doc) {
      if (std::find(names.begin(), names.end(), kv.first.as<std::string>()) == names.end()) return false;
    }
    return true;
  };
  if (keys_of(config::FieldNames::of(plant::PlantNodeConfig{}))) {
    (void)plant::read_plant_config(doc, YamlFields(where));
    return "plant node";
  }
  if (keys_of(config::FieldNames::of(recorder::RecordConfig{}))) {
    recorder::RecordConfig c;
    read_yaml(doc, YamlFields(where), "", c);
    return "recorder node";
  }
  throw std::invalid_argument(
      "no loader takes this snippet (not a scenario, a section, a node file, a wire "
      "configuration, a sweep or an experiment)");
}

TEST(Docs, EveryYamlSnippetLoads) {
  std::size_t loaded = 0, yaml_only = 0;
  std::vector<Snippet> all = markdown_snippets();
  const std::size_t from_docs = all.size();
  for (auto& s : header_snippets()) all.push_back(s);
  ASSERT_GT(from_docs, 0u);
  for (const Snippet& s : all) {
    SCOPED_TRACE(s.where + ":\n" + s.text);
    try {
      const YAML::Node doc = YAML::Load(s.text);
      const std::string loader = load(doc, s.where);
      if (loader.empty()) {
        ++yaml_only;  // an experiment file's keys
      } else {
        ++loaded;
      }
    } catch (const std::exception& e) {
      ADD_FAILURE() << s.where << ": " << e.what();
    }
  }
  std::cout << loaded << " snippets loaded, " << yaml_only << " parsed as YAML only, " << from_docs
            << " from docs/\n";
  EXPECT_GT(loaded, 2u);
}

}  // namespace
}  // namespace ntvarm::launch
