// The schedule of `recorder play` (ReplayPacer): never early, the recorded gaps divided by the rate, catch-up
// after lateness (the timeline is kept), a new schedule after a pause, one message per step while paused.
//
// The pacer runs on a simulated clock: a sleep moves simulated time to its deadline, and each read of the
// clock costs 1 µs (so a busy-wait, which only reads the clock, advances too). Pauses, steps and stops happen
// at chosen simulated times. Every bound is then exact up to those reads: a release is never before its due
// time, and at most kSlack after it (a few reads per loop round; far below the 2 ms pause poll).
// One test on the real clock checks the monotonic clock's sleeps are never early.
#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <map>

#include "ntvarm/recorder/replay_pacer.hpp"

namespace ntvarm::recorder {
namespace {

using std::chrono::microseconds;
using std::chrono::milliseconds;
using time_point = PacerClock::time_point;

constexpr std::uint64_t kT0 = 1700000000000000000ull;
constexpr std::uint64_t kMs = 1000000ull;
constexpr auto kRead = microseconds(1);    // the simulated cost of one clock read
constexpr auto kSlack = microseconds(20);  // a handful of reads after the due time

class SimulatedClock final : public PacerClock {
 public:
  time_point now() const override {
    const time_point t = t_;
    t_ += kRead;
    fire();
    return t;
  }
  void sleep_until(time_point t) const override {
    if (t > t_) t_ = t;
    fire();
  }
  // `action` runs once simulated time has reached `t` (as a signal handler would act on RunControl).
  void at(std::chrono::nanoseconds since_start, std::function<void()> action) {
    actions_.emplace(start() + since_start, std::move(action));
  }
  void advance(std::chrono::nanoseconds d) { t_ += d; }
  static time_point start() { return time_point(std::chrono::hours(1)); }
  std::chrono::duration<double> elapsed() const { return t_ - start(); }

 private:
  void fire() const {
    while (!actions_.empty() && actions_.begin()->first <= t_) {
      auto action = std::move(actions_.begin()->second);
      actions_.erase(actions_.begin());
      action();
    }
  }
  mutable time_point t_ = start();
  mutable std::multimap<time_point, std::function<void()>> actions_;
};

double ms(std::chrono::duration<double> d) { return 1e3 * d.count(); }

// The simulated time of a release is at or after `due` and at most kSlack after it.
void expect_released_at(const SimulatedClock& clock, std::chrono::duration<double> due) {
  EXPECT_GE(clock.elapsed(), due) << "released early";
  EXPECT_LE(clock.elapsed(), due + kSlack)
      << "released late: " << ms(clock.elapsed()) << " ms, due " << ms(due) << " ms";
}

TEST(ReplayPacer, RejectsBadRatesAndSpins) {
  EXPECT_THROW(ReplayPacer(-1.0), std::invalid_argument);
  EXPECT_THROW(ReplayPacer(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  EXPECT_THROW(ReplayPacer(std::numeric_limits<double>::infinity()), std::invalid_argument);
  EXPECT_THROW(ReplayPacer(1.0, std::chrono::microseconds(-1)), std::invalid_argument);
}

TEST(ReplayPacer, KeepsTheRecordedGapsDividedByTheRate) {
  for (const double rate : {1.0, 2.0, 0.25}) {
    for (const auto spin : {microseconds(0), microseconds(2000)}) {
      SCOPED_TRACE(testing::Message() << "rate " << rate << " spin " << spin.count() << " us");
      SimulatedClock clock;
      ReplayPacer pacer(rate, spin, clock);
      RunControl control;
      ASSERT_EQ(pacer.wait(kT0, control), ReplayPacer::Outcome::kDue);
      expect_released_at(clock, std::chrono::duration<double>(0));
      // The schedule's origin is the first clock read of the first wait.
      for (const std::uint64_t log_ms : {10u, 50u, 300u, 2000u}) {
        ASSERT_EQ(pacer.wait(kT0 + log_ms * kMs, control), ReplayPacer::Outcome::kDue);
        expect_released_at(clock, std::chrono::duration<double>(1e-3 * static_cast<double>(log_ms) / rate));
      }
    }
  }
}

TEST(ReplayPacer, RateZeroDoesNotWait) {
  SimulatedClock clock;
  ReplayPacer pacer(0.0, microseconds(0), clock);
  RunControl control;
  // 100 messages a second apart: at rate 1 this would take 99 s.
  for (std::uint64_t k = 0; k < 100; ++k)
    ASSERT_EQ(pacer.wait(kT0 + k * 1000 * kMs, control), ReplayPacer::Outcome::kDue);
  EXPECT_LE(clock.elapsed(), 100 * kSlack);
}

TEST(ReplayPacer, CatchesUpAfterBeingLateAndKeepsTheTimeline) {
  SimulatedClock clock;
  ReplayPacer pacer(1.0, microseconds(0), clock);
  RunControl control;
  ASSERT_EQ(pacer.wait(kT0, control), ReplayPacer::Outcome::kDue);
  clock.advance(milliseconds(800));  // the player was held up for 0.8 s
  // Due at 0.5 s: already late, released at once.
  const auto late = clock.elapsed();
  ASSERT_EQ(pacer.wait(kT0 + 500 * kMs, control), ReplayPacer::Outcome::kDue);
  expect_released_at(clock, late);
  // Due at 1.0 s on the recorded timeline (a schedule restarted at the late message would say 1.3 s).
  ASSERT_EQ(pacer.wait(kT0 + 1000 * kMs, control), ReplayPacer::Outcome::kDue);
  expect_released_at(clock, milliseconds(1000));
}

TEST(ReplayPacer, AResumeRestartsTheScheduleFromTheHeldMessage) {
  SimulatedClock clock;
  ReplayPacer pacer(1.0, microseconds(0), clock);
  RunControl control;
  ASSERT_EQ(pacer.wait(kT0, control), ReplayPacer::Outcome::kDue);
  control.pause();
  clock.at(milliseconds(400), [&] { control.resume(); });
  // Due at 0.1 s, held by the pause until 0.4 s; the paused pacer looks every 2 ms.
  ASSERT_EQ(pacer.wait(kT0 + 100 * kMs, control), ReplayPacer::Outcome::kDue);
  EXPECT_GE(clock.elapsed(), milliseconds(400));
  EXPECT_LE(clock.elapsed(), milliseconds(402) + kSlack);
  const auto released = clock.elapsed();
  // The next one keeps its recorded gap of 0.2 s to the held message, from the held message's release.
  ASSERT_EQ(pacer.wait(kT0 + 300 * kMs, control), ReplayPacer::Outcome::kDue);
  EXPECT_GE(clock.elapsed(), released + milliseconds(200) - kSlack);
  EXPECT_LE(clock.elapsed(), released + milliseconds(200) + kSlack);
}

TEST(ReplayPacer, StepsReleaseOneMessageEachWhilePausedAndStopEndsAWait) {
  SimulatedClock clock;
  ReplayPacer pacer(1.0, microseconds(0), clock);
  RunControl control;
  control.pause();
  control.request_step();
  control.request_step();
  // Two steps: two messages, however far apart they were recorded, at once.
  EXPECT_EQ(pacer.wait(kT0, control), ReplayPacer::Outcome::kStepped);
  EXPECT_EQ(pacer.wait(kT0 + 5000 * kMs, control), ReplayPacer::Outcome::kStepped);
  EXPECT_LE(clock.elapsed(), 2 * kSlack);
  // No step left: the third is held until the stop at 0.3 s.
  clock.at(milliseconds(300), [&] { control.request_stop(); });
  EXPECT_EQ(pacer.wait(kT0 + 5001 * kMs, control), ReplayPacer::Outcome::kStopped);
  EXPECT_GE(clock.elapsed(), milliseconds(300));
  EXPECT_LE(clock.elapsed(), milliseconds(302) + kSlack);
}

TEST(ReplayPacer, AStopEndsAWaitForAFarMessage) {
  SimulatedClock clock;
  ReplayPacer pacer(1.0, microseconds(0), clock);
  RunControl control;
  ASSERT_EQ(pacer.wait(kT0, control), ReplayPacer::Outcome::kDue);
  // Due in an hour; the pacer sleeps at most 20 ms at a time, so a stop at 50 ms ends it by 60 ms.
  clock.at(milliseconds(50), [&] { control.request_stop(); });
  EXPECT_EQ(pacer.wait(kT0 + 3600ull * 1000 * kMs, control), ReplayPacer::Outcome::kStopped);
  EXPECT_LE(clock.elapsed(), milliseconds(60) + kSlack);
}

TEST(ReplayPacer, RestartBeginsANewScheduleForTheNextPass) {
  SimulatedClock clock;
  ReplayPacer pacer(1.0, microseconds(0), clock);
  RunControl control;
  ASSERT_EQ(pacer.wait(kT0, control), ReplayPacer::Outcome::kDue);
  ASSERT_EQ(pacer.wait(kT0 + 200 * kMs, control), ReplayPacer::Outcome::kDue);
  pacer.restart();
  // The second pass starts at the file's first log time again: due at once, and the next 0.2 s later.
  const auto pass = clock.elapsed();
  ASSERT_EQ(pacer.wait(kT0, control), ReplayPacer::Outcome::kDue);
  expect_released_at(clock, pass);
  ASSERT_EQ(pacer.wait(kT0 + 200 * kMs, control), ReplayPacer::Outcome::kDue);
  EXPECT_GE(clock.elapsed(), pass + milliseconds(200));
  EXPECT_LE(clock.elapsed(), pass + milliseconds(200) + 2 * kSlack);
}

// The real clock: a monotonic sleep to an absolute deadline never returns before it.
TEST(MonotonicClock, SleepsAreNeverEarly) {
  const PacerClock& clock = monotonic_clock();
  for (const auto d : {microseconds(1), microseconds(300), microseconds(5000)}) {
    const auto deadline = clock.now() + d;
    clock.sleep_until(deadline);
    EXPECT_GE(clock.now(), deadline);
  }
  const auto before = clock.now();
  clock.sleep_until(before - milliseconds(1));  // a deadline in the past returns at once
  EXPECT_GE(clock.now(), before);
}

}  // namespace
}  // namespace ntvarm::recorder
