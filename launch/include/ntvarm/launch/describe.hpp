// What `ntv describe` prints and docs/controllers.md and docs/scenarios.md hold, made from the declarations
// (ntvarm/config/field.hpp): the controller registry's types and parameters, the nodes' configurations and
// the scenario file's keys.
#pragma once

#include <string>
#include <vector>

#include "ntvarm/control/controller_registry.hpp"
#include "ntvarm/node/config_archives.hpp"

namespace ntvarm::launch {

/// A type's parameters with the defaults it declares (throws std::invalid_argument for an unknown type).
std::vector<FieldRow> controller_rows(const ControllerRegistry& registry, const std::string& type);
/// "adaptive state, parameter estimates, model-free" (empty when none).
std::string capability_text(const ControllerCapabilities& capabilities);

/// `ntv describe controllers`: one line per type (text) or a table (markdown).
std::string describe_controllers(const ControllerRegistry& registry, bool markdown);
/// `ntv describe controller TYPE`.
std::string describe_controller(const ControllerRegistry& registry, const std::string& type, bool markdown);
/// docs/controllers.md.
std::string controllers_document(const ControllerRegistry& registry);

/// The node names `ntv describe node` knows.
std::vector<std::string> described_nodes();
/// `ntv describe node NAME` (throws std::invalid_argument for an unknown name).
std::string describe_node(const std::string& name, bool markdown);
/// `ntv describe scenario`.
std::string describe_scenario(bool markdown);
/// docs/scenarios.md.
std::string scenarios_document();

}  // namespace ntvarm::launch
