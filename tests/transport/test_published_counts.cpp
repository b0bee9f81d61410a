// Writers count what DDS accepted; PublishedCounts adds the writers of a node per topic for its summary.

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "ntvarm/transport/published_counts.hpp"
#include "test_support.hpp"

namespace ntvarm::transport {
namespace {

TEST(PublishedCounts, CountsEveryAcceptedWritePerTopicAcrossWriters) {
  Participant participant = testing::make_participant();
  Topic<msg::JointState> states(participant, testing::unique_topic("published_states"));
  Topic<msg::JointCommand> commands(participant, testing::unique_topic("published_commands"));
  Writer<msg::JointState> a(participant, states);
  Writer<msg::JointState> b(participant, states);
  Writer<msg::JointCommand> c(participant, commands);
  EXPECT_EQ(a.written(), 0u);

  Sample<msg::JointState> s;
  testing::fill(*s, 1);
  for (int i = 0; i < 5; ++i) a.write(s);
  for (int i = 0; i < 2; ++i) b.write(s);
  EXPECT_EQ(a.written(), 5u);
  EXPECT_EQ(b.written(), 2u);

  PublishedCounts counts;
  counts.add(a).add(b).add(c);
  EXPECT_EQ(counts.by_topic().at(states.name()), 7u);
  EXPECT_EQ(counts.by_topic().at(commands.name()), 0u);  // a writer that wrote nothing is still listed

  const nlohmann::json j = nlohmann::json::parse(counts.to_json());
  EXPECT_EQ(j.at(states.name()).get<std::uint64_t>(), 7u);
  EXPECT_EQ(j.at(commands.name()).get<std::uint64_t>(), 0u);
  EXPECT_EQ(j.size(), 2u);
}

TEST(PublishedCounts, ARefusedWriteIsNotCounted) {
  Participant participant = testing::make_participant();
  Topic<msg::JointCommand> commands(participant, testing::unique_topic("published_refused"));
  Writer<msg::JointCommand> w(participant, commands);
  Sample<msg::JointCommand> c;
  testing::fill(*c, 1);
  w.write(c);
  // A sequence longer than its IDL bound (MAX_JOINTS): DDS refuses the sample, write() throws.
  double data[17] = {};
  msg::JointCommand raw{};
  raw.tau = dds_sequence_double{17, 17, data, false};
  EXPECT_THROW(w.write(raw), DdsError);
  EXPECT_EQ(w.written(), 1u);
}

TEST(PublishedCounts, NoWritersGiveAnEmptyObject) { EXPECT_EQ(PublishedCounts().to_json(), "{}"); }

}  // namespace
}  // namespace ntvarm::transport
