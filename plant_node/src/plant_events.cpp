#include "ntvarm/plant/plant_events.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>
#include <sstream>
#include <stdexcept>

namespace ntvarm::plant {

Eigen::VectorXd PlantEvents::disturbance(double t, Eigen::Index n) const {
  Eigen::VectorXd tau(n);
  disturbance_into(t, tau);
  return tau;
}

void PlantEvents::disturbance_into(double t, Eigen::Ref<Eigen::VectorXd> tau) const {
  tau.setZero();
  for (const Disturbance& d : disturbances) {
    if (t < d.start || t >= d.stop) continue;
    const double shape = d.frequency > 0.0 ? std::sin(2.0 * M_PI * d.frequency * (t - d.start)) : 1.0;
    tau += shape * d.amplitude;
  }
}

void PlantEvents::validate(std::size_t dof) const {
  for (const PayloadChange& p : payload_changes) {
    if (p.link < 0 || static_cast<std::size_t>(p.link) >= dof) {
      throw std::invalid_argument("payload change: link " + std::to_string(p.link) +
                                  " out of range (robot has " + std::to_string(dof) + " links)");
    }
    if (!(p.mass > 0.0) || !std::isfinite(p.mass))
      throw std::invalid_argument("payload change: mass must be > 0");
    if (!std::isfinite(p.time)) throw std::invalid_argument("payload change: time must be finite");
  }
  for (const Disturbance& d : disturbances) {
    if (d.amplitude.size() != static_cast<Eigen::Index>(dof) || !d.amplitude.allFinite()) {
      throw std::invalid_argument("disturbance: amplitude needs " + std::to_string(dof) + " finite values");
    }
    if (!(d.stop > d.start) || !(d.frequency >= 0.0)) {
      throw std::invalid_argument("disturbance: needs start < stop and frequency >= 0");
    }
  }
}

namespace {

[[noreturn]] void fail(const std::string& path, const YAML::Node& node, const std::string& what) {
  std::ostringstream os;
  os << path << ":" << node.Mark().line + 1 << ": " << what;
  throw std::invalid_argument(os.str());
}

void check_keys(const std::string& path, const YAML::Node& map, const std::set<std::string>& allowed) {
  if (!map.IsMap()) fail(path, map, "expected a mapping");
  for (const auto& kv : map) {
    const auto key = kv.first.as<std::string>();
    if (!allowed.count(key)) fail(path, kv.first, "unknown key '" + key + "'");
  }
}

template <class T>
T get(const std::string& path, const YAML::Node& map, const std::string& key, T fallback) {
  const YAML::Node n = map[key];
  if (!n) return fallback;
  try {
    return n.as<T>();
  } catch (const YAML::Exception&) {
    fail(path, n, "key '" + key + "' has the wrong type");
  }
}

}  // namespace

PlantEvents load_plant_events(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::invalid_argument(path + ": cannot open the events file");
  } catch (const YAML::ParserException& e) {
    throw std::invalid_argument(path + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  PlantEvents events;
  if (root.IsNull()) return events;
  check_keys(path, root, {"payload_changes", "disturbances", "noise"});
  if (const YAML::Node list = root["payload_changes"]) {
    if (!list.IsSequence()) fail(path, list, "payload_changes must be a list");
    for (const auto& item : list) {
      check_keys(path, item, {"time", "link", "mass"});
      events.payload_changes.push_back(
          {get(path, item, "time", 0.0), get(path, item, "link", 0), get(path, item, "mass", 0.0)});
    }
  }
  if (const YAML::Node list = root["disturbances"]) {
    if (!list.IsSequence()) fail(path, list, "disturbances must be a list");
    for (const auto& item : list) {
      check_keys(path, item, {"start", "stop", "frequency", "amplitude"});
      Disturbance d;
      d.start = get(path, item, "start", 0.0);
      d.stop = get(path, item, "stop", 1e300);
      d.frequency = get(path, item, "frequency", 0.0);
      const auto amp = get(path, item, "amplitude", std::vector<double>{});
      d.amplitude = Eigen::Map<const Eigen::VectorXd>(amp.data(), static_cast<Eigen::Index>(amp.size()));
      events.disturbances.push_back(d);
    }
  }
  if (const YAML::Node noise = root["noise"]) {
    check_keys(path, noise, {"distribution", "position", "velocity", "seed"});
    try {
      events.noise.distribution =
          parse_noise_distribution(get(path, noise, "distribution", std::string("none")));
    } catch (const std::invalid_argument& e) {
      fail(path, noise["distribution"], e.what());
    }
    events.noise.position = get(path, noise, "position", 0.0);
    events.noise.velocity = get(path, noise, "velocity", 0.0);
    events.noise.seed = get(path, noise, "seed", std::uint64_t{1});
  }
  return events;
}

PayloadChange parse_payload_change(const std::string& text) {
  PayloadChange p;
  char c1 = 0, c2 = 0;
  std::istringstream is(text);
  if (!(is >> p.time >> c1 >> p.link >> c2 >> p.mass) || c1 != ':' || c2 != ':' || !is.eof()) {
    throw std::invalid_argument("payload change '" + text + "': expected TIME:LINK:MASS, e.g. 3.0:1:10");
  }
  return p;
}

}  // namespace ntvarm::plant
