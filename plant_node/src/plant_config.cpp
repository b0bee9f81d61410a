#include "ntvarm/plant/plant_config.hpp"

#include "ntvarm/node/config_archives.hpp"

namespace ntvarm::plant {
namespace {

std::string key(const std::string& where, const char* name) {
  return where.empty() ? name : where + "." + name;
}

// The lists of a plant mapping (External fields: read item by item through their own declarations).
void read_lists(const YAML::Node& map, const YamlFields& f, const std::string& where, std::size_t dof,
                PlantSettings& s) {
  if (!map.IsMap()) return;
  const std::string changes = key(where, "payload_changes");
  s.payload_changes = read_yaml_list<PayloadChange>(map["payload_changes"], f, changes, dof);
  for (std::size_t i = 0; i < s.payload_changes.size(); ++i) {
    if (dof && static_cast<std::size_t>(s.payload_changes[i].link) >= dof) {
      f.fail(map["payload_changes"][i]["link"], changes + "[" + std::to_string(i) + "].link",
             "the robot has links 0.." + std::to_string(dof - 1));
    }
  }
  const std::string forces = key(where, "disturbances");
  s.disturbances = read_yaml_list<Disturbance>(map["disturbances"], f, forces, dof);
  for (std::size_t i = 0; i < s.disturbances.size(); ++i) {
    if (s.disturbances[i].stop <= s.disturbances[i].start)
      f.fail(map["disturbances"][i], forces + "[" + std::to_string(i) + "]", "stop must come after start");
  }
}

}  // namespace

PlantSettings read_plant_settings(const YAML::Node& map, const YamlFields& f, const std::string& where,
                                  std::size_t dof) {
  PlantSettings s;
  read_yaml(map, f, where, s, dof);
  read_lists(map, f, where, dof, s);
  return s;
}

PlantNodeConfig read_plant_config(const YAML::Node& map, const YamlFields& f, std::size_t dof) {
  PlantNodeConfig c;
  read_yaml(map, f, "", c, dof);
  read_lists(map, f, "", dof, c.settings);
  if (map.IsMap()) c.pauses = read_yaml_list<StepPause>(map["pauses"], f, "pauses", dof);
  for (std::size_t i = 1; i < c.pauses.size(); ++i) {
    if (c.pauses[i].step <= c.pauses[i - 1].step)
      f.fail(map["pauses"][i]["step"], "pauses[" + std::to_string(i) + "].step", "steps must increase");
  }
  return c;
}

YAML::Node write_plant_config(const PlantNodeConfig& c) {
  YAML::Node node = write_yaml(c);
  if (!c.settings.payload_changes.empty())
    node["payload_changes"] = write_yaml_list(c.settings.payload_changes);
  if (!c.settings.disturbances.empty()) node["disturbances"] = write_yaml_list(c.settings.disturbances);
  if (!c.pauses.empty()) node["pauses"] = write_yaml_list(c.pauses);
  return node;
}

}  // namespace ntvarm::plant
