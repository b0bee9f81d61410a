#include <exception>
#include <iostream>
#include <map>

#include "verbs.hpp"

int main(int argc, char** argv) {
  CLI::App app{"ntv: front end of the ntvarm adaptive-control testbed"};
  app.require_subcommand(1);
  std::map<CLI::App*, ntvarm::cli::Run> verbs;
  const auto add = [&](ntvarm::cli::Run (*adder)(CLI::App&)) {
    const std::size_t before = app.get_subcommands({}).size();
    ntvarm::cli::Run run = adder(app);
    verbs[app.get_subcommands({})[before]] = std::move(run);
  };
  add(ntvarm::cli::add_dynamics_verb);
  add(ntvarm::cli::add_switch_verb);
  add(ntvarm::cli::add_sim_verb);
  add(ntvarm::cli::add_wire_verb);
  add(ntvarm::cli::add_launch_verb);
  add(ntvarm::cli::add_experiment_verb);
  add(ntvarm::cli::add_compare_verb);
  add(ntvarm::cli::add_security_verb);
  add(ntvarm::cli::add_sweep_verb);
  add(ntvarm::cli::add_robot_verb);
  add(ntvarm::cli::add_describe_verb);
  CLI11_PARSE(app, argc, argv);
  try {
    for (const auto& [sub, run] : verbs) {
      if (sub->parsed()) return run();
    }
  } catch (const std::exception& e) {
    std::cerr << "ntv: error: " << e.what() << "\n";
    return 2;
  }
  return 1;
}
