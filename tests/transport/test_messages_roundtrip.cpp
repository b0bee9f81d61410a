// Every message type survives a write/read through DDS inside one process, unchanged in every member.

#include <gtest/gtest.h>

#include <algorithm>

#include "../support/matched_endpoints.hpp"
#include "test_support.hpp"

namespace ntvarm::transport {
namespace {

using testing::fill;

// Serialized sample as a string: sortable and comparable, and failure output shows the bytes.
template <class T>
std::string cdr_string(const T& sample) {
  const std::vector<std::byte> bytes = serialize(sample);
  return {reinterpret_cast<const char*>(bytes.data()), bytes.size()};
}

template <class T>
class MessageRoundTrip : public ::testing::Test {};

using AllMessages = ::testing::Types<msg::JointState, msg::JointCommand, msg::Reference,
                                     msg::ParameterEstimate, msg::ControllerSelect, msg::ControllerStatus,
                                     msg::PlantEvent, msg::PlantStatus, msg::NodeStatus, msg::SimControl>;
TYPED_TEST_SUITE(MessageRoundTrip, AllMessages);

TYPED_TEST(MessageRoundTrip, EveryMemberArrivesUnchanged) {
  using T = TypeParam;
  Participant participant = testing::make_participant();
  Topic<T> topic(participant, testing::unique_topic("roundtrip"));
  Writer<T> writer(participant, topic, QosProfile::keep_all());
  Reader<T> reader(participant, topic, QosProfile::keep_all());
  WaitSet waitset(participant);
  waitset.attach(reader, 0);
  ASSERT_TRUE(ntvarm::testing::wait_for_matched_readers(writer, 1, std::chrono::seconds(2)));

  // Three instances (different keys), so keep-last semantics cannot drop any.
  std::vector<std::string> sent;
  for (std::uint32_t seed = 1; seed <= 3; ++seed) {
    Sample<T> sample;
    fill(*sample, seed);
    writer.write(sample);
    sent.push_back(cdr_string(*sample));
  }
  // The comparison below is meaningful only if fill() set members away from their zero defaults.
  ASSERT_NE(sent.front(), cdr_string(T{}));

  const std::vector<Received<T>> received = testing::take_valid(reader, waitset, 3, std::chrono::seconds(2));
  ASSERT_EQ(received.size(), 3u);
  std::vector<std::string> got;
  for (const Received<T>& r : received) {
    EXPECT_TRUE(r.info.instance_alive);
    EXPECT_GT(r.info.source_timestamp_ns, 0);
    got.push_back(cdr_string(*r.data));
  }
  // CDR covers every member, so equal bytes mean equal samples.
  std::sort(sent.begin(), sent.end());
  std::sort(got.begin(), got.end());
  EXPECT_EQ(sent, got);
}

TEST(MessageRoundTrip, JointStateValuesAreBitExact) {
  Participant participant = testing::make_participant();
  Topic<msg::JointState> topic(participant, testing::unique_topic("joint_state"));
  Writer<msg::JointState> writer(participant, topic);
  Reader<msg::JointState> reader(participant, topic);
  WaitSet waitset(participant);
  waitset.attach(reader, 7);
  ASSERT_TRUE(ntvarm::testing::wait_for_matched_readers(writer, 1, std::chrono::seconds(2)));

  Sample<msg::JointState> state;
  fill(*state, 4);
  const Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(16, -3.14159, 3.14159);
  assign_joints(state->q, q, "q");
  writer.write(state);

  const auto received = testing::take_valid(reader, waitset, 1, std::chrono::seconds(2));
  ASSERT_EQ(received.size(), 1u);
  const msg::JointState& s = *received[0].data;
  EXPECT_EQ(s.robot_id, 4u);
  EXPECT_EQ(s.step, 1004u);
  EXPECT_EQ(s.flags, ntvarm_msg_STATE_NOISY | ntvarm_msg_STATE_HOLD_ACTIVE);
  // Doubles travel as their IEEE bits: exact equality is the right test.
  EXPECT_EQ(joints_to_vector(s.q, "q", 16), q);
  EXPECT_EQ(joints_to_vector(s.qd_true, "qd_true"), testing::pattern(6, 0.4 * 4));
}

TEST(MessageRoundTrip, TakeEachVisitsValidSamplesOnce) {
  testing::SelfLoop<msg::JointCommand> loop("take_each");
  ASSERT_TRUE(loop.matched());
  auto& [participant, topic, writer, reader, waitset] = loop;

  constexpr int kCount = 20;
  Sample<msg::JointCommand> command;
  fill(*command, 1);
  for (int k = 0; k < kCount; ++k) {
    command->step = static_cast<std::uint64_t>(k);
    writer.write(command);
  }
  std::vector<std::uint64_t> steps;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  while (steps.size() < kCount && std::chrono::steady_clock::now() < deadline) {
    waitset.wait(std::chrono::milliseconds(100));
    // A small batch exercises the reuse of the reader's buffers across calls.
    reader.take_each(
        [&](const msg::JointCommand& c, const SampleInfo& info) {
          EXPECT_TRUE(info.valid_data);
          EXPECT_EQ(view(c.tau), testing::pattern(16, 10.0));
          steps.push_back(c.step);
        },
        3);
  }
  std::vector<std::uint64_t> expected(kCount);
  for (int k = 0; k < kCount; ++k) expected[static_cast<std::size_t>(k)] = static_cast<std::uint64_t>(k);
  // Reliable keep-all from one writer: every step, in order.
  EXPECT_EQ(steps, expected);
}

// A sample swapped out of the reader's slot is the one taken, and the sample swapped in is what the next
// take fills: with the same sizes its buffers are reused, so neither take allocates nor copies.
TEST(MessageRoundTrip, TakeEachInPlaceHandsOverTheTakenSampleAndRefillsWhatWasSwappedIn) {
  testing::SelfLoop<msg::JointState> loop("take_in_place");
  ASSERT_TRUE(loop.matched());
  auto& [participant, topic, writer, reader, waitset] = loop;
  const auto send = [&](std::uint64_t step, double base) {
    Sample<msg::JointState> s;
    s->step = step;
    for (auto* seq : {&s->q, &s->qd, &s->q_true, &s->qd_true})
      assign_joints(*seq, testing::pattern(3, base), "joints");
    writer.write(s);
  };
  const auto take_one = [&](Sample<msg::JointState>& mine) {
    std::size_t taken = 0;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
    while (taken == 0 && std::chrono::steady_clock::now() < deadline) {
      waitset.wait(std::chrono::milliseconds(100));
      taken += reader.take_each_in_place(
          [&](Sample<msg::JointState>& slot, const SampleInfo&) {
            using std::swap;
            swap(slot, mine);
          },
          1);
    }
    return taken;
  };

  Sample<msg::JointState> mine;
  send(1, 1.0);
  ASSERT_EQ(take_one(mine), 1u);  // the slot gets the empty sample
  EXPECT_EQ(mine->step, 1u);
  EXPECT_EQ(view(mine->qd_true), testing::pattern(3, 1.0));
  const double* first_buffer = mine->q._buffer;

  send(2, 7.0);
  ASSERT_EQ(take_one(mine), 1u);  // the slot gets step 1's sample
  EXPECT_EQ(mine->step, 2u);
  EXPECT_EQ(view(mine->q), testing::pattern(3, 7.0));

  send(3, 11.0);
  Sample<msg::JointState> third;
  ASSERT_EQ(take_one(third), 1u);
  EXPECT_EQ(third->step, 3u);
  EXPECT_EQ(view(third->q), testing::pattern(3, 11.0));
  EXPECT_EQ(view(third->qd_true), testing::pattern(3, 11.0));
  EXPECT_EQ(third->q._buffer, first_buffer) << "the take allocated instead of filling the slot's buffers";
  EXPECT_EQ(view(mine->q), testing::pattern(3, 7.0)) << "a sample handed over changed with a later take";
}

}  // namespace
}  // namespace ntvarm::transport
