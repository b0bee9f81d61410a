// Each verb of `ntv` adds a CLI11 subcommand and returns the function that runs it.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <string>

namespace ntvarm::cli {

using Run = std::function<int()>;

/// The folder of the running ntv binary (build/bin): where the node executables are.
std::string executable_dir();

Run add_dynamics_verb(CLI::App& app);
Run add_switch_verb(CLI::App& app);
Run add_sim_verb(CLI::App& app);
Run add_wire_verb(CLI::App& app);
Run add_launch_verb(CLI::App& app);
Run add_experiment_verb(CLI::App& app);
Run add_compare_verb(CLI::App& app);
Run add_security_verb(CLI::App& app);
Run add_sweep_verb(CLI::App& app);
Run add_robot_verb(CLI::App& app);
Run add_describe_verb(CLI::App& app);

}  // namespace ntvarm::cli
