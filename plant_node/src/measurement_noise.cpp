#include "ntvarm/plant/measurement_noise.hpp"

#include <cmath>
#include <stdexcept>

namespace ntvarm::plant {

NoiseDistribution parse_noise_distribution(const std::string& name) {
  if (name == "none") return NoiseDistribution::none;
  if (name == "uniform") return NoiseDistribution::uniform;
  if (name == "gaussian" || name == "normal") return NoiseDistribution::gaussian;
  throw std::invalid_argument("unknown noise distribution '" + name + "' (none, uniform, gaussian)");
}

MeasurementNoise::MeasurementNoise(NoiseConfig config) : config_(config), rng_(config.seed) {
  reconfigure(config);
}

void MeasurementNoise::reconfigure(NoiseConfig config) {
  if (!(config.position >= 0.0) || !(config.velocity >= 0.0) || !std::isfinite(config.position) ||
      !std::isfinite(config.velocity)) {
    throw std::invalid_argument("noise amplitudes must be finite and non-negative");
  }
  if (config.seed != config_.seed) rng_.seed(config.seed);
  config_ = config;
}

double MeasurementNoise::draw(double scale) {
  if (config_.distribution == NoiseDistribution::uniform) {
    return std::uniform_real_distribution<double>(-scale, scale)(rng_);
  }
  return std::normal_distribution<double>(0.0, scale)(rng_);
}

void MeasurementNoise::apply(Eigen::VectorXd& q, Eigen::VectorXd& qd) {
  if (!active()) return;
  for (Eigen::Index i = 0; i < q.size(); ++i) q(i) += draw(config_.position);
  for (Eigen::Index i = 0; i < qd.size(); ++i) qd(i) += draw(config_.velocity);
}

}  // namespace ntvarm::plant
