// The arm's link frames as foxglove.FrameTransforms messages (JSON, the schema Foxglove's 3D panel reads):
// forward kinematics of a joint vector, one transform per link from its parent (the first from "base"),
// and the tool. Frame names are the model's link names with a prefix, so the measured arm and its
// reference ("reference/") are two trees; the reference tree hangs from "base" by an identity transform.
#pragma once

#include <cstdint>
#include <string>

#include "ntvarm/dynamics/data.hpp"
#include "ntvarm/model/model.hpp"

namespace ntvarm::viz {

inline constexpr const char* kBaseFrame = "base";
inline constexpr const char* kReferencePrefix = "reference/";

// The JSON schema of foxglove.FrameTransforms (schemaEncoding jsonschema).
std::string frame_transforms_schema();

class FrameTransformer {
 public:
  FrameTransformer(Model model, std::string prefix);

  // The message for joint positions q at `stamp_ns` (CLOCK_REALTIME); empty when q is not one finite value
  // per joint (such a sample is skipped, not drawn).
  std::string transforms_json(const Eigen::VectorXd& q, std::uint64_t stamp_ns);

 private:
  Model model_;
  Data data_;
  std::string prefix_;
};

}  // namespace ntvarm::viz
