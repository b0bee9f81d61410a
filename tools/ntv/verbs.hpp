// Each verb of `ntv` adds a CLI11 subcommand and returns the function that runs it.
#pragma once

#include <functional>

#include <CLI/CLI.hpp>

namespace ntvarm::cli {

using Run = std::function<int()>;

Run add_dynamics_verb(CLI::App& app);
Run add_switch_verb(CLI::App& app);
Run add_wire_verb(CLI::App& app);
Run add_launch_verb(CLI::App& app);
Run add_experiment_verb(CLI::App& app);
Run add_compare_verb(CLI::App& app);

}  // namespace ntvarm::cli
