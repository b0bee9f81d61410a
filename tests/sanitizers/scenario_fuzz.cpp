// libFuzzer target over the scenario parser: YAML text to a checked Scenario. Every input is parsed or
// refused with a ScenarioError ("file:line: key: what"); any other exception aborts (the fuzzer reports it),
// as do a crash, a leak, undefined behaviour, a hang or runaway memory.
#include <cstddef>
#include <cstdint>
#include <string>

#include "ntvarm/launch/scenario.hpp"
#include "ntvarm/node/yaml_fields.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const YAML::Node root = ntvarm::parse_yaml(text, "fuzz.yaml");
    // Relative paths (robot, initial_controller_state) resolve in the working folder, the seed corpus.
    (void)ntvarm::launch::parse_scenario(root, "fuzz.yaml", ".");
  } catch (const ntvarm::YamlError&) {
    // refused, with a message naming the line and key
  }
  return 0;
}
