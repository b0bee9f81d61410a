#include "ntvarm/viz/frame_transforms.hpp"

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "ntvarm/dynamics/algorithms.hpp"

namespace ntvarm::viz {

using nlohmann::json;

namespace {

json number_properties(std::initializer_list<const char*> keys) {
  json p = json::object();
  for (const char* k : keys) p[k] = {{"type", "number"}};
  return p;
}

json transform(const std::string& parent, const std::string& child, const Placement& p,
               std::uint64_t stamp_ns) {
  const Eigen::Quaterniond r(p.rotation);
  return {{"timestamp", {{"sec", stamp_ns / 1000000000ull}, {"nsec", stamp_ns % 1000000000ull}}},
          {"parent_frame_id", parent},
          {"child_frame_id", child},
          {"translation", {{"x", p.translation.x()}, {"y", p.translation.y()}, {"z", p.translation.z()}}},
          {"rotation", {{"x", r.x()}, {"y", r.y()}, {"z", r.z()}, {"w", r.w()}}}};
}

}  // namespace

std::string frame_transforms_schema() {
  const json time = {{"type", "object"},
                     {"properties",
                      {{"sec", {{"type", "integer"}, {"minimum", 0}}},
                       {"nsec", {{"type", "integer"}, {"minimum", 0}, {"maximum", 999999999}}}}}};
  const json frame_transform = {
      {"title", "foxglove.FrameTransform"},
      {"type", "object"},
      {"properties",
       {{"timestamp", time},
        {"parent_frame_id", {{"type", "string"}}},
        {"child_frame_id", {{"type", "string"}}},
        {"translation", {{"type", "object"}, {"properties", number_properties({"x", "y", "z"})}}},
        {"rotation", {{"type", "object"}, {"properties", number_properties({"x", "y", "z", "w"})}}}}}};
  return json{{"title", "foxglove.FrameTransforms"},
              {"type", "object"},
              {"properties", {{"transforms", {{"type", "array"}, {"items", frame_transform}}}}}}
      .dump();
}

FrameTransformer::FrameTransformer(Model model, std::string prefix)
    : model_(std::move(model)), data_(model_), prefix_(std::move(prefix)) {}

std::string FrameTransformer::transforms_json(const Eigen::VectorXd& q, std::uint64_t stamp_ns) {
  if (q.size() != static_cast<Eigen::Index>(model_.dof()) || !q.allFinite()) return {};
  forward_kinematics(model_, data_, q);
  json list = json::array();
  if (!prefix_.empty())
    list.push_back(transform(kBaseFrame, prefix_ + kBaseFrame, Placement::identity(), stamp_ns));
  std::string parent = prefix_ + kBaseFrame;
  for (std::size_t i = 0; i < model_.dof(); ++i) {
    const std::string child = prefix_ + model_.links[i].name;
    list.push_back(transform(parent, child, data_.parent_to_link[i], stamp_ns));
    parent = child;
  }
  list.push_back(transform(parent, prefix_ + "tool", model_.tool, stamp_ns));
  return json{{"transforms", list}}.dump();
}

}  // namespace ntvarm::viz
