// Topic remapping: the parse errors name the rule, and a remapped participant's topics meet a plain
// participant's topic of the target name (the property wire_node relies on).

#include <gtest/gtest.h>

#include <stdexcept>

#include "../support/matched_endpoints.hpp"
#include "test_support.hpp"

namespace ntvarm::transport {
namespace {

TEST(TopicRemap, ResolvesRulesAndLeavesOtherNames) {
  const TopicRemap remap = TopicRemap::parse({"ntvarm/joint_state=wire/ntvarm/joint_state"});
  EXPECT_EQ(remap.resolve("ntvarm/joint_state"), "wire/ntvarm/joint_state");
  EXPECT_EQ(remap.resolve("ntvarm/joint_command"), "ntvarm/joint_command");
  EXPECT_TRUE(TopicRemap().empty());
}

TEST(TopicRemap, RejectsMalformedRules) {
  for (const char* bad : {"no_equals", "=to", "from=", "a=b c", "a=b\"", "ntvarm/x=y*"}) {
    try {
      (void)TopicRemap::parse({bad});
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW((void)TopicRemap::parse({"a=b", "a=c"}), std::invalid_argument);
}

TEST(TopicRemap, RemappedWriterReachesReaderOfTheTargetName) {
  Participant plain = testing::make_participant();
  Participant remapped(plain.domain_id());  // same process: joins the domain made above
  const std::string asked = testing::unique_topic("remap_asked");
  const std::string target = testing::unique_topic("remap_target");
  remapped.set_topic_remap(TopicRemap::parse({asked + "=" + target}));

  Topic<msg::JointState> writer_topic(remapped, asked);
  EXPECT_EQ(writer_topic.name(), target);
  Topic<msg::JointState> reader_topic(plain, target);
  Topic<msg::JointState> unmapped_topic(plain, asked);
  Writer<msg::JointState> writer(remapped, writer_topic);
  Reader<msg::JointState> reader(plain, reader_topic);
  Reader<msg::JointState> unmapped(plain, unmapped_topic);
  ASSERT_TRUE(ntvarm::testing::wait_for_matched_writers(reader, 1, std::chrono::seconds(2)));
  Sample<msg::JointState> s;
  testing::fill(*s, 3);
  writer.write(s);
  WaitSet waitset(plain);
  waitset.attach(reader, 0);
  EXPECT_EQ(testing::take_valid(reader, waitset, 1, std::chrono::seconds(2)).size(), 1u);
  EXPECT_EQ(unmapped.matched_writers(), 0);
  EXPECT_TRUE(unmapped.take().empty());
}

}  // namespace
}  // namespace ntvarm::transport
