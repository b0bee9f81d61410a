// ntv describe: the fields, defaults, units and ranges of every declared configuration (controllers, nodes,
// the scenario file), and the generated docs/controllers.md and docs/scenarios.md.
#include <fstream>
#include <iostream>
#include <memory>

#include "ntvarm/controller/node_controllers.hpp"
#include "ntvarm/launch/describe.hpp"
#include "verbs.hpp"

namespace ntvarm::cli {

namespace {
struct DescribeOptions {
  bool markdown = false;
  std::string type, node, docs_dir;
};
}  // namespace

Run add_describe_verb(CLI::App& app) {
  auto o = std::make_shared<DescribeOptions>();
  CLI::App* sub = app.add_subcommand("describe", "the fields, defaults, units and ranges of a configuration");
  sub->add_flag("--markdown", o->markdown, "print Markdown tables");
  sub->add_option("--write-docs", o->docs_dir,
                  "write DIR/controllers.md and DIR/scenarios.md (the generated docs) and exit");
  CLI::App* controllers = sub->add_subcommand("controllers", "every controller type");
  CLI::App* controller = sub->add_subcommand("controller", "one controller type's parameters");
  controller->add_option("type", o->type, "controller type")->required();
  CLI::App* node = sub->add_subcommand("node", "a node's configuration file");
  node->add_option(
          "name", o->node,
          "node name: " +
              [] {
                std::string list;
                for (const auto& n : launch::described_nodes()) list += (list.empty() ? "" : ", ") + n;
                return list;
              }())
      ->required();
  CLI::App* scenario = sub->add_subcommand("scenario", "the keys of a scenario file");
  return [o, sub, controllers, controller, node, scenario]() {
    const ControllerRegistry registry = controller::node_controller_registry(false);
    if (!o->docs_dir.empty()) {
      for (const auto& [file, text] :
           {std::pair{std::string("controllers.md"), launch::controllers_document(registry)},
            std::pair{std::string("scenarios.md"), launch::scenarios_document()}}) {
        std::ofstream out(o->docs_dir + "/" + file);
        out << text;
        if (!out) throw std::runtime_error("cannot write " + o->docs_dir + "/" + file);
        std::cout << o->docs_dir << "/" << file << "\n";
      }
      return 0;
    }
    if (controllers->parsed()) {
      std::cout << launch::describe_controllers(registry, o->markdown);
    } else if (controller->parsed()) {
      std::cout << launch::describe_controller(registry, o->type, o->markdown);
    } else if (node->parsed()) {
      std::cout << launch::describe_node(o->node, o->markdown);
    } else if (scenario->parsed()) {
      std::cout << launch::describe_scenario(o->markdown);
    } else {
      std::cout << sub->help();
      return 1;
    }
    return 0;
  };
}

}  // namespace ntvarm::cli
