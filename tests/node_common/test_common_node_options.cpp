// The common node options (common_node_options.hpp) refuse a --run-id the bus cannot carry: NodeStatus holds
// at most 48 characters of it (string<48>, cut to fit when written), and the nodes compare it whole, so a
// longer id would make every node of the run look like another run's; wildcard characters would turn the
// run's DDS partition into a pattern that matches other runs' partitions.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "ntvarm/node/common_node_options.hpp"

namespace ntvarm {
namespace {

// Parses `args` as a node would; returns CLI11's message, empty when they were accepted.
std::string parse_error(const std::vector<std::string>& args, CommonNodeOptions& o) {
  CLI::App app;
  add_identity_options(app, o);
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them in reverse
  try {
    app.parse(reversed);
  } catch (const CLI::ParseError& e) {
    return e.what();
  }
  return "";
}

TEST(CommonNodeOptions, RunIdsTheStatusCanCarryAreTaken) {
  CommonNodeOptions o;
  EXPECT_EQ(parse_error({"--run-id", "18c2f0a1b2c3d4e5-12345"}, o), "");
  EXPECT_EQ(o.run_id, "18c2f0a1b2c3d4e5-12345");
  const std::string longest(48, 'a');
  EXPECT_EQ(parse_error({"--run-id", longest}, o), "");
  EXPECT_EQ(o.run_id, longest);
  EXPECT_EQ(parse_error({"--run-id", ""}, o), "");  // the default partition
}

TEST(CommonNodeOptions, RunIdsTooLongOrWithWildcardsAreRefused) {
  for (const std::string& id : {std::string(49, 'a'), std::string("run*"), std::string("r?n"),
                                std::string("[ab]"), std::string("a\\b")}) {
    CommonNodeOptions o;
    EXPECT_NE(parse_error({"--run-id", id}, o).find("run id"), std::string::npos) << id;
  }
}

}  // namespace
}  // namespace ntvarm
