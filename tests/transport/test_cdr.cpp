// The bytes a reader hands to a recorder are the CDR serialize() produces, and they decode back to the
// sample; bytes that are not a valid sample are rejected.

#include <gtest/gtest.h>

#include <cstring>

#include "../support/matched_endpoints.hpp"
#include "test_support.hpp"

namespace ntvarm::transport {
namespace {

TEST(Cdr, TakeSerializedMatchesSerializeAndDecodes) {
  Participant participant = testing::make_participant();
  Topic<msg::JointState> topic(participant, testing::unique_topic("cdr"));
  Writer<msg::JointState> writer(participant, topic);
  Reader<msg::JointState> reader(participant, topic);
  WaitSet waitset(participant);
  waitset.attach(reader, 0);
  ASSERT_TRUE(ntvarm::testing::wait_for_matched_readers(writer, 1, std::chrono::seconds(2)));

  Sample<msg::JointState> state;
  testing::fill(*state, 3);
  writer.write(state);
  ASSERT_FALSE(waitset.wait(std::chrono::seconds(2)).empty());
  const std::vector<SerializedSample> raw = reader.take_serialized();
  ASSERT_EQ(raw.size(), 1u);
  ASSERT_TRUE(raw[0].info.valid_data);
  // Header 00 01 = little-endian plain CDR (XCDR1), what MCAP readers expect for "cdr".
  ASSERT_GE(raw[0].cdr.size(), 4u);
  EXPECT_EQ(raw[0].cdr[0], std::byte{0});
  EXPECT_EQ(raw[0].cdr[1], std::byte{1});

  const std::vector<std::byte> expected = serialize(*state);
  // DDS may pad the payload to a multiple of 4 (recorded in the header options); the content must agree.
  ASSERT_GE(raw[0].cdr.size(), expected.size());
  EXPECT_TRUE(std::equal(expected.begin() + 4, expected.end(), raw[0].cdr.begin() + 4));

  const Sample<msg::JointState> decoded = deserialize<msg::JointState>(raw[0].cdr);
  EXPECT_EQ(serialize(*decoded), expected);
  EXPECT_EQ(view(decoded->q), view(state->q));
}

TEST(Cdr, TakeSerializedIntoAReusedBufferGivesTheSameBytes) {
  testing::SelfLoop<msg::JointState> loop("cdr_reuse");
  ASSERT_TRUE(loop.matched());
  auto& [participant, topic, writer, reader, waitset] = loop;

  // A buffer left over from a bigger batch with longer samples: it must come back with exactly what was
  // taken.
  std::vector<SerializedSample> out(5);
  for (SerializedSample& s : out) s.cdr.assign(4096, std::byte{0x5a});
  std::vector<std::vector<std::byte>> expected;
  for (int k = 1; k <= 2; ++k) {
    Sample<msg::JointState> state;
    testing::fill(*state, 2);
    state->step = static_cast<std::uint64_t>(k);
    writer.write(state);
    expected.push_back(serialize(*state));
  }
  std::size_t taken = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  std::vector<std::vector<std::byte>> got;
  while (got.size() < 2 && std::chrono::steady_clock::now() < deadline) {
    waitset.wait(std::chrono::milliseconds(100));
    taken = reader.take_serialized(out, 8);
    EXPECT_EQ(taken, out.size());
    for (const SerializedSample& s : out) {
      if (s.info.valid_data) got.push_back(s.cdr);
    }
  }
  ASSERT_EQ(got.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    ASSERT_GE(got[k].size(), expected[k].size());
    ASSERT_LE(got[k].size(), expected[k].size() + 3);  // at most the padding to a multiple of 4
    EXPECT_TRUE(std::equal(expected[k].begin() + 4, expected[k].end(), got[k].begin() + 4)) << k;
  }
  EXPECT_EQ(reader.take_serialized(out, 8), 0u);
  EXPECT_TRUE(out.empty());
}

TEST(Cdr, BigEndianInputDecodes) {
  Sample<msg::Reference> ref;
  testing::fill(*ref, 2);
  std::vector<std::byte> le = serialize(*ref);
  // Hand-made big-endian image of the same sample: robot_id (u32), step (u64), sim_time, then 3 sequences of
  // (u32 length, doubles), each item aligned to its size in the payload.
  std::vector<std::byte> be = {std::byte{0}, std::byte{0}, std::byte{0}, std::byte{0}};
  auto put = [&](const void* p, std::size_t n) {
    while ((be.size() - 4) % n != 0) be.push_back(std::byte{0});
    const auto* b = static_cast<const std::byte*>(p);
    for (std::size_t i = 0; i < n; ++i) be.push_back(b[n - 1 - i]);
  };
  put(&ref->robot_id, 4);
  put(&ref->step, 8);
  put(&ref->sim_time, 8);
  for (const dds_sequence_double* s : {&ref->q_d, &ref->qd_d, &ref->qdd_d}) {
    put(&s->_length, 4);
    for (std::uint32_t i = 0; i < s->_length; ++i) put(&s->_buffer[i], 8);
  }
  const Sample<msg::Reference> decoded = deserialize<msg::Reference>(be);
  EXPECT_EQ(serialize(*decoded), le);
}

TEST(Cdr, MalformedInputIsRejected) {
  Sample<msg::JointState> state;
  testing::fill(*state, 1);
  const std::vector<std::byte> good = serialize(*state);

  EXPECT_THROW(deserialize<msg::JointState>(std::span(good.data(), 3)), std::invalid_argument);
  // Cut inside the last sequence.
  EXPECT_THROW(deserialize<msg::JointState>(std::span(good.data(), good.size() - 12)), std::invalid_argument);

  std::vector<std::byte> bad_header = good;
  bad_header[1] = std::byte{0x42};
  EXPECT_THROW(deserialize<msg::JointState>(bad_header), std::invalid_argument);

  // q's length follows the scalars; the assertion below guards the layout assumption.
  std::vector<std::byte> over_bound = good;
  const std::size_t q_length_at = 4 + 32;  // robot_id 4 + pad 4 + step 8 + sim_time 8 + wall time 8
  std::uint32_t length = 0;
  std::memcpy(&length, over_bound.data() + q_length_at, 4);
  ASSERT_EQ(length, 6u) << "layout assumption of this test";
  length = 17;  // over the bound of 16
  std::memcpy(over_bound.data() + q_length_at, &length, 4);
  EXPECT_THROW(deserialize<msg::JointState>(over_bound), std::invalid_argument);
}

}  // namespace
}  // namespace ntvarm::transport
