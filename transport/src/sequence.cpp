#include "ntvarm/transport/sequence.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ntvarm::transport {

namespace {
std::invalid_argument sequence_error(std::string_view field, const std::string& why) {
  return std::invalid_argument(std::string(field) + ": " + why);
}

// Index of the first entry that is NaN or infinite, or -1.
Eigen::Index first_not_finite(const double* data, Eigen::Index n) {
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!std::isfinite(data[i])) return i;
  }
  return -1;
}
}  // namespace

std::string_view describe(SequenceProblem problem) {
  switch (problem) {
    case SequenceProblem::none:
      return "no problem";
    case SequenceProblem::exceeds_bound:
      return "longer than its bound";
    case SequenceProblem::wrong_size:
      return "not of the expected size";
    case SequenceProblem::not_finite:
      return "has a NaN or infinite entry";
  }
  return "unknown problem";
}

SequenceProblem check_sequence(const dds_sequence_double& seq, std::uint32_t bound,
                               std::optional<std::size_t> expected_size) noexcept {
  const std::uint32_t length = seq._buffer ? seq._length : 0;
  if (length > bound) return SequenceProblem::exceeds_bound;
  if (expected_size && length != *expected_size) return SequenceProblem::wrong_size;
  if (first_not_finite(seq._buffer, length) >= 0) return SequenceProblem::not_finite;
  return SequenceProblem::none;
}

void assign_sequence(dds_sequence_double& seq, const Eigen::Ref<const Eigen::VectorXd>& v,
                     std::uint32_t bound, std::string_view field) {
  const auto n = static_cast<std::size_t>(v.size());
  if (n > bound) {
    throw sequence_error(field, std::to_string(n) + " elements exceed the bound of " + std::to_string(bound));
  }
  if (const Eigen::Index bad = first_not_finite(v.data(), v.size()); bad >= 0) {
    throw sequence_error(field, "element " + std::to_string(bad) + " is " + std::to_string(v[bad]));
  }
  // Only a buffer DDS may free (_release) is ours to reuse or replace; any other belongs to the caller.
  if (seq._buffer == nullptr || !seq._release || seq._maximum < n) {
    auto* buffer = static_cast<double*>(dds_alloc(std::max<std::size_t>(n, 1) * sizeof(double)));
    if (seq._buffer != nullptr && seq._release) dds_free(seq._buffer);
    seq._buffer = buffer;
    seq._maximum = static_cast<std::uint32_t>(std::max<std::size_t>(n, 1));
    seq._release = true;
  }
  for (std::size_t i = 0; i < n; ++i) seq._buffer[i] = v[static_cast<Eigen::Index>(i)];
  seq._length = static_cast<std::uint32_t>(n);
}

Eigen::VectorXd to_vector(const dds_sequence_double& seq, std::uint32_t bound, std::string_view field,
                          std::optional<std::size_t> expected_size) {
  const std::uint32_t length = seq._buffer ? seq._length : 0;
  switch (check_sequence(seq, bound, expected_size)) {
    case SequenceProblem::none:
      break;
    case SequenceProblem::exceeds_bound:
      throw sequence_error(field,
                           std::to_string(length) + " elements exceed the bound of " + std::to_string(bound));
    case SequenceProblem::wrong_size:
      throw sequence_error(
          field, "has " + std::to_string(length) + " elements, expected " + std::to_string(*expected_size));
    case SequenceProblem::not_finite: {
      const Eigen::Index bad = first_not_finite(seq._buffer, length);
      throw sequence_error(field,
                           "element " + std::to_string(bad) + " is " + std::to_string(seq._buffer[bad]));
    }
  }
  return view(seq);
}

}  // namespace ntvarm::transport
