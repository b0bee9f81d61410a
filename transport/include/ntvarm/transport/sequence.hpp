#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string_view>

#include "ntvarm/msg/messages.hpp"

namespace ntvarm::transport {

// Bounded sequences of double (dds_sequence_double) <-> Eigen vectors, with the checks a node needs before it
// trusts or sends a vector.

enum class SequenceProblem { none, exceeds_bound, wrong_size, not_finite };

std::string_view describe(SequenceProblem problem);

// What is wrong with seq for a field of the given bound (and expected length, when given); none if nothing.
SequenceProblem check_sequence(const dds_sequence_double& seq, std::uint32_t bound,
                               std::optional<std::size_t> expected_size = std::nullopt) noexcept;

// Copies v into seq (reusing its buffer when DDS owns it and it is large enough). Throws
// std::invalid_argument naming `field` when v is longer than bound or has a NaN/inf entry; seq is unchanged
// then.
void assign_sequence(dds_sequence_double& seq, const Eigen::Ref<const Eigen::VectorXd>& v,
                     std::uint32_t bound, std::string_view field);
inline void assign_joints(dds_sequence_double& seq, const Eigen::Ref<const Eigen::VectorXd>& v,
                          std::string_view field) {
  assign_sequence(seq, v, msg::kMaxJoints, field);
}
inline void assign_parameters(dds_sequence_double& seq, const Eigen::Ref<const Eigen::VectorXd>& v,
                              std::string_view field) {
  assign_sequence(seq, v, msg::kMaxParameters, field);
}

// Copies seq into a vector; throws std::invalid_argument naming `field` when check_sequence finds a problem.
Eigen::VectorXd to_vector(const dds_sequence_double& seq, std::uint32_t bound, std::string_view field,
                          std::optional<std::size_t> expected_size = std::nullopt);
inline Eigen::VectorXd joints_to_vector(const dds_sequence_double& seq, std::string_view field,
                                        std::optional<std::size_t> expected_size = std::nullopt) {
  return to_vector(seq, msg::kMaxJoints, field, expected_size);
}

// Unchecked, copy-free view of seq's elements.
inline Eigen::Map<const Eigen::VectorXd> view(const dds_sequence_double& seq) noexcept {
  return {seq._buffer, static_cast<Eigen::Index>(seq._buffer ? seq._length : 0)};
}

}  // namespace ntvarm::transport
