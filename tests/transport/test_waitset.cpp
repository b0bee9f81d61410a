// WaitSet: times out when nothing happens, wakes on data and on wake(), and names what triggered. A reader's
// data listener: called as samples arrive, and no more once removed.

#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "../support/matched_endpoints.hpp"
#include "ntvarm/transport/data_listener.hpp"
#include "test_support.hpp"

namespace ntvarm::transport {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

TEST(WaitSet, TimesOutWithoutData) {
  Participant participant = testing::make_participant();
  Topic<msg::JointState> topic(participant, testing::unique_topic("waitset_timeout"));
  Reader<msg::JointState> reader(participant, topic);
  WaitSet waitset(participant);
  waitset.attach(reader, 3);

  const auto start = Clock::now();
  const std::vector<std::int64_t> triggered = waitset.wait(milliseconds(100));
  const auto elapsed = Clock::now() - start;
  EXPECT_TRUE(triggered.empty());
  // DDS sleeps on a condition variable with an absolute deadline: never early; the upper margin only has to
  // absorb scheduling on a loaded 2-core machine.
  EXPECT_GE(elapsed, milliseconds(100));
  EXPECT_LT(elapsed, milliseconds(1000));
}

TEST(WaitSet, ReportsTheReaderWithData) {
  Participant participant = testing::make_participant();
  Topic<msg::JointState> states(participant, testing::unique_topic("waitset_states"));
  Topic<msg::JointCommand> commands(participant, testing::unique_topic("waitset_commands"));
  Reader<msg::JointState> state_reader(participant, states);
  Reader<msg::JointCommand> command_reader(participant, commands);
  Writer<msg::JointCommand> command_writer(participant, commands);
  WaitSet waitset(participant);
  waitset.attach(state_reader, 1);
  waitset.attach(command_reader, 2);
  EXPECT_THROW(waitset.attach(state_reader, 2), std::invalid_argument);
  EXPECT_THROW(waitset.attach(state_reader, -4), std::invalid_argument);
  ASSERT_TRUE(ntvarm::testing::wait_for_matched_readers(command_writer, 1, std::chrono::seconds(2)));

  Sample<msg::JointCommand> c;
  testing::fill(*c, 1);
  command_writer.write(c);
  EXPECT_EQ(waitset.wait(std::chrono::seconds(2)), std::vector<std::int64_t>{2});
  // Still unread: the condition stays triggered until the sample is read or taken.
  EXPECT_EQ(waitset.wait(milliseconds(0)), std::vector<std::int64_t>{2});
  EXPECT_EQ(command_reader.read().size(), 1u);
  EXPECT_TRUE(waitset.wait(milliseconds(20)).empty());
  EXPECT_EQ(command_reader.take().size(), 1u);  // read samples can still be taken
  EXPECT_TRUE(command_reader.take().empty());

  waitset.detach(2);
  command_writer.write(c);
  EXPECT_TRUE(waitset.wait(milliseconds(50)).empty());
  EXPECT_THROW(waitset.detach(2), std::invalid_argument);
}

TEST(WaitSet, WakeFromAnotherThread) {
  Participant participant = testing::make_participant();
  WaitSet waitset(participant);
  const auto start = Clock::now();
  std::thread waker([&] {
    std::this_thread::sleep_for(milliseconds(50));
    waitset.wake();
  });
  const std::vector<std::int64_t> triggered = waitset.wait(std::chrono::seconds(5));
  const auto elapsed = Clock::now() - start;
  waker.join();
  EXPECT_EQ(triggered, std::vector<std::int64_t>{WaitSet::kWakeToken});
  EXPECT_GE(elapsed, milliseconds(50));
  EXPECT_LT(elapsed, milliseconds(2000));
  // wait() cleared the wake-up.
  EXPECT_TRUE(waitset.wait(milliseconds(20)).empty());
}

TEST(DataListener, TakesAsSamplesArriveAndStopsWhenRemoved) {
  testing::SelfLoop<msg::JointState> loop("data_listener");
  auto& [participant, topic, writer, reader, waitset] = loop;
  std::atomic<std::uint64_t> taken{0}, step_sum{0};
  reader.set_data_listener([&] {
    reader.take_each([&](const msg::JointState& s, const SampleInfo&) {
      ++taken;
      step_sum += s.step;
    });
  });
  ASSERT_TRUE(ntvarm::testing::wait_for_matched_readers(writer, 1, std::chrono::seconds(3)));
  Sample<msg::JointState> state;
  for (std::uint64_t k = 1; k <= 10; ++k) {
    state->step = k;
    writer.write(state);
  }
  EXPECT_TRUE(testing::eventually([&] { return taken == 10; }, milliseconds(2000)));
  EXPECT_EQ(step_sum, 55u);
  reader.set_data_listener({});
  for (std::uint64_t k = 11; k <= 15; ++k) {
    state->step = k;
    writer.write(state);
  }
  // The five stay in the reader for the node's own take.
  std::vector<Received<msg::JointState>> rest;
  testing::eventually(
      [&] {
        for (auto& r : reader.take()) rest.push_back(std::move(r));
        return rest.size() >= 5;
      },
      milliseconds(2000));
  EXPECT_EQ(rest.size(), 5u);
  EXPECT_EQ(taken, 10u);
}

// The guard nodes declare after the members their callback uses: going out of scope, it removes the callback
// and waits for a call in progress, so those members are still there for the whole call (destroyed in
// reverse order of declaration, they go only after it).
TEST(DataListener, GuardWaitsForTheCallInProgressBeforeTheMembersDeclaredBeforeItGo) {
  testing::SelfLoop<msg::JointState> loop("data_listener_guard");
  auto& [participant, topic, writer, reader, waitset] = loop;
  ASSERT_TRUE(ntvarm::testing::wait_for_matched_readers(writer, 1, std::chrono::seconds(3)));
  std::atomic<bool> entered{false}, member_alive{true}, used_after_destruction{false};
  std::atomic<int> calls{0};
  {
    struct Member {
      std::atomic<bool>& alive;
      ~Member() { alive = false; }
    } member{member_alive};
    const DataListener listener(reader, [&] {
      ++calls;
      entered = true;
      std::this_thread::sleep_for(milliseconds(200));  // the scope ends meanwhile
      if (!member_alive) used_after_destruction = true;
      reader.take();
    });
    Sample<msg::JointState> state;
    writer.write(state);
    ASSERT_TRUE(testing::eventually([&] { return entered.load(); }, milliseconds(2000)));
  }
  EXPECT_FALSE(used_after_destruction);
  EXPECT_FALSE(member_alive);
  // Removed: a later sample calls nothing.
  const int before = calls;
  Sample<msg::JointState> state;
  writer.write(state);
  EXPECT_TRUE(testing::eventually([&] { return !reader.take().empty(); }, milliseconds(2000)));
  EXPECT_EQ(calls, before);
}

TEST(DataListener, ResetAndMoveRemoveOnce) {
  testing::SelfLoop<msg::JointState> loop("data_listener_move");
  auto& [participant, topic, writer, reader, waitset] = loop;
  ASSERT_TRUE(ntvarm::testing::wait_for_matched_readers(writer, 1, std::chrono::seconds(3)));
  std::atomic<int> calls{0};
  DataListener outer;
  EXPECT_FALSE(outer.active());
  {
    DataListener inner(reader, [&] {
      ++calls;
      reader.take();
    });
    outer = std::move(inner);
  }  // the moved-from guard removes nothing
  EXPECT_TRUE(outer.active());
  Sample<msg::JointState> state;
  writer.write(state);
  EXPECT_TRUE(testing::eventually([&] { return calls > 0; }, milliseconds(2000)));
  outer.reset();
  EXPECT_FALSE(outer.active());
  const int before = calls;
  writer.write(state);
  EXPECT_TRUE(testing::eventually([&] { return !reader.take().empty(); }, milliseconds(2000)));
  EXPECT_EQ(calls, before);
}

}  // namespace
}  // namespace ntvarm::transport
