// Matched counts follow discovery, partitions and QoS compatibility; transient-local reaches late joiners.

#include <gtest/gtest.h>

#include <optional>
#include <vector>

#include "../support/matched_endpoints.hpp"
#include "test_support.hpp"

namespace ntvarm::transport {
namespace {

using std::chrono::milliseconds;

TEST(Discovery, MatchedCountsFollowReaders) {
  Participant participant = testing::make_participant();
  Topic<msg::PlantStatus> topic(participant, testing::unique_topic("matched"));
  Writer<msg::PlantStatus> writer(participant, topic);
  EXPECT_EQ(writer.matched_readers(), 0);
  EXPECT_FALSE(ntvarm::testing::wait_for_matched_readers(writer, 1, milliseconds(50)));
  {
    Reader<msg::PlantStatus> a(participant, topic);
    Reader<msg::PlantStatus> b(participant, topic);
    EXPECT_TRUE(ntvarm::testing::wait_for_matched_readers(writer, 2, std::chrono::seconds(2)));
    EXPECT_EQ(writer.matched_readers(), 2);
    EXPECT_TRUE(ntvarm::testing::wait_for_matched_writers(a, 1, std::chrono::seconds(2)));
    EXPECT_EQ(a.matched_writers(), 1);
  }
  // Deleting the readers unmatches them.
  EXPECT_TRUE(testing::eventually([&] { return writer.matched_readers() == 0; }, std::chrono::seconds(2)));
}

TEST(Discovery, PartitionsSeparateTraffic) {
  Participant participant = testing::make_participant();
  Topic<msg::JointState> topic(participant, testing::unique_topic("partitions"));
  Writer<msg::JointState> writer(participant, topic, QosProfile::reliable().in_partitions({"robot0"}));
  Reader<msg::JointState> other(participant, topic, QosProfile::reliable().in_partitions({"robot1"}));
  Reader<msg::JointState> same(participant, topic,
                               QosProfile::reliable().in_partitions({"robot1", "robot0"}));
  Reader<msg::JointState> default_partition(participant, topic);
  EXPECT_TRUE(ntvarm::testing::wait_for_matched_writers(same, 1, std::chrono::seconds(2)));
  // Matching happens together for all local readers; allow extra time before concluding "never".
  EXPECT_FALSE(ntvarm::testing::wait_for_matched_writers(other, 1, milliseconds(200)));
  EXPECT_EQ(default_partition.matched_writers(), 0);
  EXPECT_EQ(writer.matched_readers(), 1);

  Sample<msg::JointState> s;
  testing::fill(*s, 1);
  writer.write(s);
  WaitSet waitset(participant);
  waitset.attach(same, 0);
  EXPECT_EQ(testing::take_valid(same, waitset, 1, std::chrono::seconds(2)).size(), 1u);
  EXPECT_TRUE(other.take().empty());
}

TEST(Discovery, IncompatibleReliabilityDoesNotMatch) {
  Participant participant = testing::make_participant();
  Topic<msg::JointCommand> topic(participant, testing::unique_topic("qos"));
  Writer<msg::JointCommand> writer(participant, topic, QosProfile::best_effort());
  Reader<msg::JointCommand> strict(participant, topic, QosProfile::reliable());
  Reader<msg::JointCommand> lenient(participant, topic, QosProfile::best_effort());
  EXPECT_TRUE(ntvarm::testing::wait_for_matched_writers(lenient, 1, std::chrono::seconds(2)));
  EXPECT_FALSE(ntvarm::testing::wait_for_matched_writers(strict, 1, milliseconds(200)));
}

TEST(Discovery, LatchedSampleReachesALateReader) {
  Participant participant = testing::make_participant();
  Topic<msg::ControllerStatus> topic(participant, testing::unique_topic("latched"));
  Writer<msg::ControllerStatus> writer(participant, topic, QosProfile::latched());
  Sample<msg::ControllerStatus> status;
  testing::fill(*status, 1);
  status->switch_count = 1;
  writer.write(status);
  status->switch_count = 2;  // same instance: keep-last 1 retains only this one
  writer.write(status);

  Reader<msg::ControllerStatus> late(participant, topic, QosProfile::latched());
  WaitSet waitset(participant);
  waitset.attach(late, 0);
  const auto got = testing::take_valid(late, waitset, 1, std::chrono::seconds(2));
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].data->switch_count, 2u);
  EXPECT_TRUE(late.take().empty());

  Reader<msg::ControllerStatus> volatile_reader(participant, topic, QosProfile::reliable());
  EXPECT_TRUE(ntvarm::testing::wait_for_matched_writers(volatile_reader, 1, std::chrono::seconds(2)));
  EXPECT_TRUE(volatile_reader.take().empty());
}

// A node's status log (QosProfile::status_log): a reader that matches after several statuses were written,
// as a recorder (keep-all, transient-local) can while the node announces itself, gets every one of them in
// order; with latched() it would get the last alone (above).
TEST(Discovery, StatusLogReachesALateRecorderWhole) {
  Participant participant = testing::make_participant();
  Topic<msg::ControllerStatus> topic(participant, testing::unique_topic("status_log"));
  Writer<msg::ControllerStatus> writer(participant, topic, QosProfile::status_log());
  Sample<msg::ControllerStatus> status;
  testing::fill(*status, 1);
  for (std::uint32_t k = 1; k <= 5; ++k) {
    status->switch_count = k;
    writer.write(status);
  }
  QosProfile recorder = QosProfile::keep_all();
  recorder.durability = Durability::transient_local;
  Reader<msg::ControllerStatus> late(participant, topic, recorder);
  WaitSet waitset(participant);
  waitset.attach(late, 0);
  const auto got = testing::take_valid(late, waitset, 5, std::chrono::seconds(2));
  ASSERT_EQ(got.size(), 5u);
  for (std::uint32_t k = 0; k < 5; ++k) EXPECT_EQ(got[k].data->switch_count, k + 1);
}

TEST(Discovery, InvalidQosIsRejected) {
  Participant participant = testing::make_participant();
  Topic<msg::JointState> topic(participant, testing::unique_topic("bad_qos"));
  EXPECT_THROW(Writer<msg::JointState>(participant, topic, QosProfile::reliable(0)), std::invalid_argument);
}

// dds_get_matched_* report the total, which may exceed the buffer first given (64 handles): every matched
// endpoint is listed, each as its participant (here all the same one).
TEST(Discovery, MatchedParticipantListsHoldMoreThanSixtyFourEndpoints) {
  constexpr std::size_t kCount = 70;
  Participant participant = testing::make_participant();
  Topic<msg::PlantStatus> topic(participant, testing::unique_topic("matched_many"));
  Writer<msg::PlantStatus> writer(participant, topic);
  Reader<msg::PlantStatus> reader(participant, topic);
  std::vector<Reader<msg::PlantStatus>> readers;
  std::vector<Writer<msg::PlantStatus>> writers;
  readers.reserve(kCount);
  writers.reserve(kCount);
  for (std::size_t i = 0; i < kCount; ++i) {
    readers.emplace_back(participant, topic);
    writers.emplace_back(participant, topic);
  }
  // Counted by the matched status, which has no buffer.
  ASSERT_TRUE(testing::eventually(
      [&] { return writer.matched_readers() == static_cast<std::int32_t>(kCount + 1); }, milliseconds(5000)));
  ASSERT_TRUE(testing::eventually(
      [&] { return reader.matched_writers() == static_cast<std::int32_t>(kCount + 1); }, milliseconds(5000)));
  const auto readers_seen = writer.matched_reader_participants();
  const auto writers_seen = reader.matched_writer_participants();
  EXPECT_EQ(readers_seen.size(), kCount + 1);
  EXPECT_EQ(writers_seen.size(), kCount + 1);
  for (const auto& p : readers_seen) EXPECT_EQ(p, readers_seen.front());
}

}  // namespace
}  // namespace ntvarm::transport
