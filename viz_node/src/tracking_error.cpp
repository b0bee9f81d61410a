#include "ntvarm/viz/tracking_error.hpp"

#include <iterator>
#include <nlohmann/json.hpp>
#include <vector>

namespace ntvarm::viz {

using nlohmann::json;

std::optional<TrackingErrorSample> TrackingError::add(JointsAtStep joints, bool is_reference) {
  auto& mine = is_reference ? references_ : states_;
  auto& other = is_reference ? states_ : references_;
  const auto match = other.find(joints.step);
  if (match == other.end()) {
    const std::uint64_t step = joints.step;
    mine[step] = std::move(joints);
    if (mine.size() > max_waiting_) mine.erase(mine.begin());
    return std::nullopt;
  }
  const JointsAtStep partner = std::move(match->second);
  other.erase(other.begin(), std::next(match));
  mine.erase(mine.begin(), mine.lower_bound(joints.step));
  const JointsAtStep& state = is_reference ? partner : joints;
  const JointsAtStep& reference = is_reference ? joints : partner;
  if (state.q.size() != reference.q.size()) return std::nullopt;
  TrackingErrorSample out{state.step, state.sim_time, state.q, reference.q, reference.q - state.q};
  if (!out.e.allFinite() || !std::isfinite(out.sim_time)) return std::nullopt;
  return out;
}

std::string tracking_error_json(const TrackingErrorSample& s) {
  const auto list = [](const Eigen::VectorXd& v) {
    return std::vector<double>(v.data(), v.data() + v.size());
  };
  return json{
      {"step", s.step}, {"sim_time", s.sim_time}, {"q", list(s.q)}, {"q_d", list(s.q_d)}, {"e", list(s.e)}}
      .dump();
}

std::string tracking_error_schema() {
  const json numbers = {{"type", "array"}, {"items", {{"type", "number"}}}};
  json e = numbers;
  e["description"] = "q_d - q per joint [rad]";
  return json{{"title", "ntvarm tracking error"},
              {"type", "object"},
              {"properties",
               {{"step", {{"type", "integer"}}},
                {"sim_time", {{"type", "number"}}},
                {"q", numbers},
                {"q_d", numbers},
                {"e", e}}}}
      .dump();
}

}  // namespace ntvarm::viz
