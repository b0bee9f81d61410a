// Seeded measurement noise on the published joint state (the truth stays available beside it).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <string>

namespace ntvarm::plant {

enum class NoiseDistribution { none, uniform, gaussian };

NoiseDistribution parse_noise_distribution(const std::string& name);  // throws on an unknown name

struct NoiseConfig {
  NoiseDistribution distribution = NoiseDistribution::none;
  double position = 0.0;  // uniform: half-width [rad]; gaussian: standard deviation
  double velocity = 0.0;  // same for velocities [rad/s]
  std::uint64_t seed = 1;
};

class MeasurementNoise {
 public:
  explicit MeasurementNoise(NoiseConfig config);
  bool active() const { return config_.distribution != NoiseDistribution::none; }
  /// Adds one draw per channel, in a fixed order (q then qd, joint by joint) so runs repeat exactly.
  void apply(Eigen::VectorXd& q, Eigen::VectorXd& qd);
  void reconfigure(NoiseConfig config);

 private:
  double draw(double scale);
  NoiseConfig config_;
  std::mt19937_64 rng_;
};

}  // namespace ntvarm::plant
