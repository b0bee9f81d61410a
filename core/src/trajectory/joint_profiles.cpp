#include "ntvarm/trajectory/joint_profiles.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace ntvarm {

namespace {

void require_finite(double value, const char* profile, const char* name) {
  if (!std::isfinite(value)) {
    throw std::invalid_argument(std::string(profile) + ": " + name + " must be finite");
  }
}

void require_positive(double value, const char* profile, const char* name) {
  require_finite(value, profile, name);
  if (value <= 0.0) {
    throw std::invalid_argument(std::string(profile) + ": " + name + " must be positive, got " +
                                std::to_string(value));
  }
}

void require_time(double t) {
  if (!std::isfinite(t)) throw std::invalid_argument("trajectory: time must be finite");
}

}  // namespace

CosineProfile::CosineProfile(double frequency, double amplitude, double offset)
    : frequency_(frequency), amplitude_(amplitude), offset_(offset) {
  require_positive(frequency, "cosine profile", "frequency");
  require_finite(amplitude, "cosine profile", "amplitude");
  require_finite(offset, "cosine profile", "offset");
}

JointSample CosineProfile::at(double t) const {
  require_time(t);
  const double w = frequency_ * std::numbers::pi;
  return {offset_ + amplitude_ * (1.0 - std::cos(w * t)), amplitude_ * w * std::sin(w * t),
          amplitude_ * w * w * std::cos(w * t)};
}

SineProfile::SineProfile(double frequency, double amplitude, double offset)
    : frequency_(frequency), amplitude_(amplitude), offset_(offset) {
  require_positive(frequency, "sine profile", "frequency");
  require_finite(amplitude, "sine profile", "amplitude");
  require_finite(offset, "sine profile", "offset");
}

JointSample SineProfile::at(double t) const {
  require_time(t);
  const double w = 2.0 * std::numbers::pi * frequency_;
  return {offset_ + amplitude_ * std::sin(w * t), amplitude_ * w * std::cos(w * t),
          -amplitude_ * w * w * std::sin(w * t)};
}

MinimumJerkProfile::MinimumJerkProfile(double from, double to, double start, double duration)
    : from_(from), to_(to), start_(start), duration_(duration) {
  require_finite(from, "minimum-jerk profile", "from");
  require_finite(to, "minimum-jerk profile", "to");
  require_finite(start, "minimum-jerk profile", "start");
  require_positive(duration, "minimum-jerk profile", "duration");
}

JointSample MinimumJerkProfile::at(double t) const {
  require_time(t);
  if (t <= start_) return {from_, 0.0, 0.0};
  if (t >= start_ + duration_) return {to_, 0.0, 0.0};
  const double s = (t - start_) / duration_;
  const double d = to_ - from_;
  const double s2 = s * s;
  const double s3 = s2 * s;
  return {from_ + d * s3 * (10.0 - 15.0 * s + 6.0 * s2), d / duration_ * 30.0 * s2 * (1.0 - 2.0 * s + s2),
          d / (duration_ * duration_) * 60.0 * s * (1.0 - 3.0 * s + 2.0 * s2)};
}

StepProfile::StepProfile(double from, double to, double time, double smoothing)
    : from_(from), to_(to), time_(time), smoothing_(smoothing) {
  require_finite(from, "step profile", "from");
  require_finite(to, "step profile", "to");
  require_finite(time, "step profile", "time");
  require_finite(smoothing, "step profile", "smoothing");
  if (smoothing < 0.0) throw std::invalid_argument("step profile: smoothing must be >= 0");
}

JointSample StepProfile::at(double t) const {
  require_time(t);
  if (smoothing_ > 0.0) return MinimumJerkProfile(from_, to_, time_ - 0.5 * smoothing_, smoothing_).at(t);
  return {t < time_ ? from_ : to_, 0.0, 0.0};
}

HoldProfile::HoldProfile(double value) : value_(value) { require_finite(value, "hold profile", "value"); }

JointSample HoldProfile::at(double t) const {
  require_time(t);
  return {value_, 0.0, 0.0};
}

JointSample sample(const JointProfile& profile, double t) {
  return std::visit([t](const auto& p) { return p.at(t); }, profile);
}

std::string profile_type(const JointProfile& profile) {
  static constexpr const char* kNames[] = {"cosine", "sine", "minimum_jerk", "step", "hold"};
  return kNames[profile.index()];
}

}  // namespace ntvarm
