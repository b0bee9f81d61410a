#include "ntvarm/launch/experiment.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "ntvarm/launch/claims.hpp"
#include "ntvarm/launch/json_file.hpp"
#include "ntvarm/launch/scenario_overrides.hpp"
#include "ntvarm/mrac/experiments.hpp"
#include "ntvarm/node/yaml_fields.hpp"

namespace ntvarm::launch {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::vector<std::string> texts(const YamlFields& f, const YAML::Node& node, const std::string& key) {
  std::vector<std::string> out;
  if (!node) return out;
  if (!node.IsSequence()) f.fail(node, key, "expected a list of strings");
  for (std::size_t i = 0; i < node.size(); ++i)
    out.push_back(f.text(node[i], key + "[" + std::to_string(i) + "]"));
  return out;
}

std::vector<Condition> parse_conditions(const YamlFields& f, const YAML::Node& node, const std::string& key) {
  std::vector<Condition> out;
  if (!node) return out;
  if (!node.IsSequence()) f.fail(node, key, "expected a list of {what, value, source, why}");
  for (std::size_t i = 0; i < node.size(); ++i) {
    const std::string where = key + "[" + std::to_string(i) + "]";
    f.only_keys(node[i], where, {"what", "value", "source", "why"});
    Condition c;
    c.what = f.text(f.required(node[i], where, "what"), where + ".what");
    c.value = f.text(f.required(node[i], where, "value"), where + ".value");
    c.source = f.text(f.required(node[i], where, "source"), where + ".source");
    if (c.source != "stated" && c.source != "implied" && c.source != "assumed" && c.source != "chosen")
      f.fail(node[i]["source"], where + ".source", "expected stated, implied, assumed or chosen");
    c.why = f.text(f.required(node[i], where, "why"), where + ".why");
    out.push_back(std::move(c));
  }
  return out;
}

void merge(std::vector<Condition>& into, const std::vector<Condition>& more) {
  for (const Condition& c : more) {
    auto it = std::find_if(into.begin(), into.end(), [&](const Condition& x) { return x.what == c.what; });
    if (it == into.end())
      into.push_back(c);
    else
      *it = c;
  }
}

double band_end(const YamlFields& f, const YAML::Node& node, const std::string& key) {
  double v = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, v) || std::isnan(v))
    f.fail(node, key, "expected a number (.inf allowed)");
  return v;
}

Claim parse_claim(const YamlFields& f, const YAML::Node& node, const std::string& where) {
  f.only_keys(node, where,
              {"text", "setting", "check", "runs", "than", "metric", "joint", "value", "factor", "parameters",
               "indices", "tolerance", "expected", "band", "window", "conditions"});
  Claim c;
  c.text = f.text(f.required(node, where, "text"), where + ".text");
  c.check = f.text(f.required(node, where, "check"), where + ".check");
  if (c.check != "stable" && c.check != "bound" && c.check != "worse" && c.check != "less" &&
      c.check != "estimate")
    f.fail(node["check"], where + ".check", "expected stable, bound, worse, less or estimate");
  if (node["setting"]) c.setting = f.text(node["setting"], where + ".setting");
  c.runs = texts(f, node["runs"], where + ".runs");
  if (node["than"]) c.than = f.text(node["than"], where + ".than");
  if ((c.check == "worse" || c.check == "less") && (c.than.empty() || c.runs.size() != 1))
    f.fail(node, where, "worse and less compare one run (runs: [A]) with another (than: B)");
  if (node["metric"]) {
    c.metric = f.text(node["metric"], where + ".metric");
    if (c.metric != "max_abs_error" && c.metric != "rms_error" && c.metric != "torque_rms" &&
        c.metric != "max_abs_torque")
      f.fail(node["metric"], where + ".metric",
             "expected max_abs_error, rms_error, torque_rms or max_abs_torque");
  }
  if (node["joint"]) c.joint = static_cast<int>(f.count(node["joint"], where + ".joint"));
  if (node["value"]) c.value = f.number(node["value"], where + ".value");
  if (node["factor"]) c.factor = f.number(node["factor"], where + ".factor");
  if (node["tolerance"]) c.tolerance = f.number(node["tolerance"], where + ".tolerance");
  if (node["parameters"]) c.parameters = f.numbers(node["parameters"], where + ".parameters");
  if (node["indices"]) {
    const YAML::Node list = node["indices"];
    if (!list.IsSequence()) f.fail(list, where + ".indices", "expected a list");
    for (std::size_t i = 0; i < list.size(); ++i)
      c.indices.push_back(f.count(list[i], where + ".indices[" + std::to_string(i) + "]"));
    if (c.indices.size() != c.parameters.size()) f.fail(list, where + ".indices", "one index per parameter");
  }
  if (c.check == "estimate" && c.parameters.empty()) f.fail(node, where, "estimate needs parameters");
  const std::string expected = f.text(f.required(node, where, "expected"), where + ".expected");
  if (expected != "holds" && expected != "fails")
    f.fail(node["expected"], where + ".expected", "expected holds or fails");
  c.expected_to_hold = expected == "holds";
  if (const YAML::Node band = node["band"]) {
    if (!band.IsSequence() || band.size() != 2) f.fail(band, where + ".band", "expected [low, high]");
    c.band_low = band_end(f, band[0], where + ".band[0]");
    c.band_high = band_end(f, band[1], where + ".band[1]");
    if (!(c.band_low <= c.band_high)) f.fail(band, where + ".band", "needs low <= high");
    c.has_band = true;
  }
  if (!c.expected_to_hold && !c.has_band)
    f.fail(node, where, "expected: fails needs a band: [low, high] that the measured figure stays in");
  if (node["window"]) {
    const std::string w = f.text(node["window"], where + ".window");
    if (w != "whole_run" && w != "after_transient")
      f.fail(node["window"], where + ".window", "expected whole_run or after_transient");
    c.whole_run = w == "whole_run";
    if (c.whole_run && c.metric != "max_abs_error")
      f.fail(node["window"], where + ".window", "whole_run is available for max_abs_error only");
  }
  c.conditions = parse_conditions(f, node["conditions"], where + ".conditions");
  return c;
}

// The scenario document of one robot run: the base file with the setting's and the run's overrides.
YAML::Node run_document(const Experiment& e, const ExperimentSetting& s, const ExperimentRun& r) {
  YAML::Node doc = load_yaml_file(e.scenario);
  apply_overrides(doc, s.overrides);
  apply_overrides(doc, r.overrides);
  return doc;
}

void write_series(const mrac::MracRun& run, const std::string& path) {
  std::ofstream out(path);
  for (std::size_t c = 0; c < run.column_names.size(); ++c) out << (c ? "," : "") << run.column_names[c];
  out << '\n';
  out.precision(10);
  for (std::size_t i = 0; i < run.size(); ++i) {
    for (std::size_t c = 0; c < run.columns.size(); ++c) out << (c ? "," : "") << run.columns[c][i];
    out << '\n';
  }
}

json mrac_summary(const mrac::MracRun& run) {
  const mrac::MracSummary& s = run.summary;
  const auto finite = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  return {
      {"success", true},
      {"tracking",
       {{"max_abs_error", json::array({finite(s.diverged ? INFINITY : s.max_abs_error)})},
        {"max_abs_error_whole_run", json::array({finite(s.diverged ? INFINITY : s.max_abs_error_whole_run)})},
        {"transient_s", s.transient_end},
        {"finite", !s.diverged}}},
      {"mrac",
       {{"claim", s.claim},
        {"max_abs_error", finite(s.max_abs_error)},
        {"max_abs_error_whole_run", finite(s.max_abs_error_whole_run)},
        {"mean_abs_model_output", s.mean_abs_model_output},
        {"claimed_bound", finite(s.claimed_bound)},
        {"diverged", s.diverged},
        {"divergence_time", finite(s.divergence_time)}}}};
}

// YAML scalars become numbers where they read as numbers, else strings.
json to_json(const YAML::Node& node) {
  if (node.IsMap()) {
    json out = json::object();
    for (const auto& kv : node) out[kv.first.as<std::string>()] = to_json(kv.second);
    return out;
  }
  if (node.IsSequence()) {
    json out = json::array();
    for (const auto& item : node) out.push_back(to_json(item));
    return out;
  }
  if (!node.IsScalar()) return nullptr;
  double v = 0.0;
  if (YAML::convert<double>::decode(node, v)) return v;
  return node.Scalar();
}

}  // namespace

bool ExperimentOutcome::as_expected() const {
  if (!runs_completed) return false;
  for (const ClaimOutcome& c : claims) {
    if (!c.as_expected()) return false;
  }
  return true;
}

std::vector<Condition> claim_conditions(const Experiment& e, std::size_t index) {
  const Claim& claim = e.claims.at(index);
  std::vector<Condition> out = e.conditions;
  for (const ExperimentSetting& s : e.settings) {
    if (claim.setting.empty() || s.name == claim.setting) merge(out, s.conditions);
  }
  merge(out, claim.conditions);
  return out;
}

Experiment load_experiment(const std::string& path) {
  const YAML::Node root = load_yaml_file(path);
  const YamlFields f(path);
  Experiment e;
  e.source = path;
  e.dir = fs::path(path).parent_path().string();
  f.only_keys(root, "",
              {"id", "title", "figures", "plot", "kind", "scenario", "settings", "runs", "claims",
               "plot_options", "conditions"});
  e.conditions = parse_conditions(f, root["conditions"], "conditions");
  if (root["plot_options"]) {
    if (!root["plot_options"].IsMap()) f.fail(root["plot_options"], "plot_options", "expected a mapping");
    e.plot_options = YAML::Clone(root["plot_options"]);
  }
  e.id = f.text(f.required(root, "", "id"), "id");
  e.title = f.text(f.required(root, "", "title"), "title");
  e.figures = texts(f, root["figures"], "figures");
  e.plot = f.text(f.required(root, "", "plot"), "plot");
  e.kind = f.text(f.required(root, "", "kind"), "kind");
  if (e.kind != "robot" && e.kind != "mrac_5_1" && e.kind != "mrac_5_4")
    f.fail(root["kind"], "kind", "expected robot, mrac_5_1 or mrac_5_4");
  if (e.kind == "robot") {
    e.scenario = (fs::path(e.dir) / f.text(f.required(root, "", "scenario"), "scenario")).string();
    if (!fs::exists(e.scenario)) f.fail(root["scenario"], "scenario", "no file " + e.scenario);
  }
  if (const YAML::Node settings = root["settings"]) {
    if (!settings.IsSequence()) f.fail(settings, "settings", "expected a list");
    for (std::size_t i = 0; i < settings.size(); ++i) {
      const std::string where = "settings[" + std::to_string(i) + "]";
      f.only_keys(settings[i], where, {"name", "label", "set", "conditions"});
      ExperimentSetting s;
      s.name = f.text(f.required(settings[i], where, "name"), where + ".name");
      s.label = settings[i]["label"] ? f.text(settings[i]["label"], where + ".label") : s.name;
      s.overrides = texts(f, settings[i]["set"], where + ".set");
      s.conditions = parse_conditions(f, settings[i]["conditions"], where + ".conditions");
      e.settings.push_back(std::move(s));
    }
  }
  if (e.settings.empty()) e.settings.push_back(ExperimentSetting{});
  const YAML::Node runs = f.required(root, "", "runs");
  if (!runs.IsSequence() || runs.size() == 0) f.fail(runs, "runs", "expected a non-empty list");
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::string where = "runs[" + std::to_string(i) + "]";
    f.only_keys(runs[i], where,
                {"label", "group", "set", "which", "projection", "with_theta_g", "initial_state_from"});
    ExperimentRun r;
    r.label = f.text(f.required(runs[i], where, "label"), where + ".label");
    if (runs[i]["group"]) r.group = f.text(runs[i]["group"], where + ".group");
    r.overrides = texts(f, runs[i]["set"], where + ".set");
    if (runs[i]["which"]) r.which = static_cast<int>(f.count(runs[i]["which"], where + ".which"));
    if (runs[i]["projection"]) r.projection = f.boolean(runs[i]["projection"], where + ".projection");
    if (runs[i]["with_theta_g"]) r.with_theta_g = f.boolean(runs[i]["with_theta_g"], where + ".with_theta_g");
    if (runs[i]["initial_state_from"]) {
      r.initial_state_from = f.text(runs[i]["initial_state_from"], where + ".initial_state_from");
      bool earlier = false;
      for (const ExperimentRun& before : e.runs) earlier = earlier || before.label == r.initial_state_from;
      if (!earlier)
        f.fail(runs[i]["initial_state_from"], where + ".initial_state_from", "no earlier run of that label");
    }
    e.runs.push_back(std::move(r));
  }
  if (const YAML::Node claims = root["claims"]) {
    if (!claims.IsSequence()) f.fail(claims, "claims", "expected a list");
    for (std::size_t i = 0; i < claims.size(); ++i) {
      e.claims.push_back(parse_claim(f, claims[i], "claims[" + std::to_string(i) + "]"));
      const Claim& c = e.claims.back();
      if (!c.setting.empty()) {
        bool known = false;
        for (const ExperimentSetting& s : e.settings) known = known || s.name == c.setting;
        if (!known)
          f.fail(claims[i], "claims[" + std::to_string(i) + "].setting", "no setting '" + c.setting + "'");
      }
      const std::vector<Condition> all = claim_conditions(e, e.claims.size() - 1);
      for (const char* needed : {"sampling rate", "law integration", "judging window"}) {
        if (std::none_of(all.begin(), all.end(), [&](const Condition& x) { return x.what == needed; }))
          f.fail(claims[i], "claims[" + std::to_string(i) + "]",
                 std::string("no condition '") + needed + "' (experiment, setting or claim conditions)");
      }
      for (const std::string& label : c.runs) {
        bool known = false;
        for (const ExperimentRun& r : e.runs) known = known || r.label == label;
        if (!known)
          f.fail(claims[i], "claims[" + std::to_string(i) + "].runs", "no run labelled '" + label + "'");
      }
    }
  }
  if (e.kind == "robot") {
    for (const ExperimentSetting& s : e.settings) {
      for (const ExperimentRun& r : e.runs) {
        YAML::Node doc = run_document(e, s, r);
        if (!r.initial_state_from.empty()) doc.remove("initial_controller_state");
        (void)parse_scenario(
            doc, e.scenario + " (run '" + r.label + "'" + (s.name.empty() ? "" : ", setting " + s.name) + ")",
            e.dir);
      }
    }
  }
  return e;
}

ExperimentOutcome run_experiment(const Experiment& e, const ExperimentOptions& o) {
  const auto started = std::chrono::steady_clock::now();
  const fs::path dir = fs::absolute(fs::path(o.output_dir) / e.id);
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto print = [&](const std::string& line) {
    if (o.launch.print) o.launch.print(line);
  };
  ExperimentOutcome out;
  out.dir = dir.string();
  json runs = json::array();
  std::vector<RunResult> results;
  std::size_t index = 0;
  for (const ExperimentSetting& s : e.settings) {
    std::map<std::string, std::string> folder_of;  // label -> run folder, in this setting
    for (const ExperimentRun& r : e.runs) {
      char name[16];
      std::snprintf(name, sizeof name, "run_%02zu", index++);
      const fs::path run_dir = dir / name;
      const std::string label = s.label.empty() ? r.label : r.label + " [" + s.label + "]";
      print("experiment " + e.id + ": " + label);
      json summary;
      if (e.kind == "robot") {
        YAML::Node doc = run_document(e, s, r);
        if (!r.initial_state_from.empty()) {
          doc["initial_controller_state"] = folder_of.at(r.initial_state_from) + "/controller_state.txt";
        }
        const Scenario scenario = parse_scenario(doc, e.scenario, e.dir);
        LaunchOptions lo = o.launch;
        lo.run_dir = run_dir.string();
        lo.progress = false;
        const LaunchResult lr = launch(scenario, lo);
        if (!lr.nodes_completed) {
          out.runs_completed = false;
          print("experiment " + e.id + ": run '" + label + "' failed: " + lr.failure);
        }
        summary = read_json_file(lr.summary_path);
      } else {
        fs::create_directories(run_dir);
        mrac::MracRun run;
        if (e.kind == "mrac_5_1") {
          mrac::Experiment51Options opt;
          opt.projection = r.projection;
          run = mrac::run_experiment_5_1(r.which, opt);
        } else {
          run = mrac::run_experiment_5_4(r.with_theta_g);
        }
        write_series(run, (run_dir / "series.csv").string());
        summary = mrac_summary(run);
        std::ofstream(run_dir / "summary.json") << summary.dump(1) << "\n";
      }
      folder_of[r.label] = run_dir.string();
      results.push_back(RunResult{r.label, s.name, summary});
      runs.push_back(
          {{"label", label}, {"run", r.label}, {"dir", name}, {"setting", s.name}, {"group", r.group}});
    }
  }
  json claims = json::array();
  for (std::size_t ci = 0; ci < e.claims.size(); ++ci) {
    const Claim& c = e.claims[ci];
    ClaimOutcome co = judge(c, results);
    json conditions = json::array();
    for (const Condition& k : claim_conditions(e, ci))
      conditions.push_back({{"what", k.what}, {"value", k.value}, {"source", k.source}, {"why", k.why}});
    json entry = {{"text", c.text},
                  {"setting", c.setting},
                  {"conditions", conditions},
                  {"holds", co.holds},
                  {"expected", c.expected_to_hold ? "holds" : "fails"},
                  {"as_expected", co.as_expected()},
                  {"figure", std::isfinite(co.figure) ? json(co.figure) : json("diverged")},
                  {"measured", co.measured}};
    if (c.has_band) {
      entry["band"] = {std::isfinite(c.band_low) ? json(c.band_low) : json("-inf"),
                       std::isfinite(c.band_high) ? json(c.band_high) : json("inf")};
      entry["in_band"] = co.in_band;
    }
    claims.push_back(entry);
    print(std::string("experiment ") + e.id + ": claim " + (co.holds ? "HOLDS" : "does NOT hold") + ": " +
          c.text + " (" + co.measured + ")");
    out.claims.push_back(std::move(co));
  }
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  json j = {{"id", e.id},
            {"title", e.title},
            {"figures", e.figures},
            {"plot", e.plot},
            {"kind", e.kind},
            {"source", e.source},
            {"runs", runs},
            {"claims", claims},
            {"runs_completed", out.runs_completed},
            {"as_expected", out.as_expected()},
            {"wall_time_s", out.wall_time_s}};
  if (e.plot_options.IsMap()) {
    const json options = to_json(e.plot_options);  // named: items() must not outlive a temporary
    for (const auto& [key, value] : options.items()) j[key] = value;
  }
  std::ofstream(dir / "experiment.json") << j.dump(1) << "\n";
  std::ofstream(dir / "summary.json") << j.dump(1) << "\n";
  return out;
}

}  // namespace ntvarm::launch
