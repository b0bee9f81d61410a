// Desired motions of a single joint with analytic first and second derivatives. Each profile is a small
// value type; JointProfile (a variant of them) lets a composite trajectory give every joint its own.
//
// Every constructor checks its parameters and throws std::invalid_argument naming the bad one
// (non-finite numbers, non-positive durations or frequencies).
#pragma once

#include <string>
#include <variant>

namespace ntvarm {

/// Position, velocity and acceleration of one joint at one instant.
struct JointSample {
  double q = 0.0;
  double qd = 0.0;
  double qdd = 0.0;
};

/// q(t) = offset + amplitude (1 - cos(f pi t)): the thesis's q_d = 1 - cos(pi t) (Section 5.3, f = 1) and
/// 1 - cos(f pi t) of Section 6.5 / 7.5. Starts at rest at `offset`.
class CosineProfile {
 public:
  explicit CosineProfile(double frequency = 1.0, double amplitude = 1.0, double offset = 0.0);
  JointSample at(double t) const;

 private:
  double frequency_, amplitude_, offset_;
};

/// q(t) = offset + amplitude sin(2 pi f t): the thesis's 1 + sin(2 pi f t) (Section 6.5) with the defaults.
class SineProfile {
 public:
  explicit SineProfile(double frequency = 1.0, double amplitude = 1.0, double offset = 1.0);
  JointSample at(double t) const;

 private:
  double frequency_, amplitude_, offset_;
};

/// Minimum-jerk (quintic, zero velocity and acceleration at both ends) motion from `from` at t = start to
/// `to` at t = start + duration; constant outside that interval.
class MinimumJerkProfile {
 public:
  MinimumJerkProfile(double from, double to, double start, double duration);
  JointSample at(double t) const;

 private:
  double from_, to_, start_, duration_;
};

/// A step from `from` to `to` at t = time. With smoothing > 0 the step becomes a minimum-jerk transition
/// centred on `time` and lasting `smoothing` seconds (so the commanded acceleration stays bounded); with
/// smoothing = 0 it is the ideal step (zero velocity and acceleration everywhere, value `to` from t = time
/// on).
class StepProfile {
 public:
  StepProfile(double from, double to, double time, double smoothing = 0.0);
  JointSample at(double t) const;

 private:
  double from_, to_, time_, smoothing_;
};

/// q(t) = value.
class HoldProfile {
 public:
  explicit HoldProfile(double value = 0.0);
  JointSample at(double t) const;

 private:
  double value_;
};

using JointProfile = std::variant<CosineProfile, SineProfile, MinimumJerkProfile, StepProfile, HoldProfile>;

JointSample sample(const JointProfile& profile, double t);

/// Short type name of the alternative held ("cosine", "sine", "minimum_jerk", "step", "hold").
std::string profile_type(const JointProfile& profile);

}  // namespace ntvarm
