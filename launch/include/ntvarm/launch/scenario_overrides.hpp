// Command-line overrides of scenario values ("duration=2", "controller.controllers[0].params.kp=100"),
// applied to the parsed YAML before the scenario is checked, so overridden values are checked like the rest.
#pragma once

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

namespace ntvarm::launch {

/// Each override is PATH=VALUE; PATH is keys separated by '.', with [i] for list items; VALUE is parsed as
/// YAML (a number, a list "[1, 2]", a mapping "{type: none}"). Missing mappings on the path are created.
/// Throws std::invalid_argument naming the override for a malformed one.
void apply_overrides(YAML::Node& document, const std::vector<std::string>& overrides);

}  // namespace ntvarm::launch
