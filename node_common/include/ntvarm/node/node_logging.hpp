// Log set-up shared by the node executables: every line starts with the node's name, so a launcher that
// merges the logs of several nodes keeps them apart.
#pragma once

#include <string>

namespace ntvarm {

/// level: trace, debug, info, warn, error.
void setup_node_logging(const std::string& node_name, const std::string& level = "info");

/// Domain id from NTVARM_DOMAIN_ID when set, else the fallback.
unsigned domain_from_environment(unsigned fallback);

}  // namespace ntvarm
