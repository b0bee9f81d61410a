#pragma once
// Rewrites a damaged or truncated MCAP file into a valid, indexed one holding everything still readable:
// every message of every intact chunk (and loose messages), schemas, channels, metadata and attachments:
// what a scan of the file finds joined with what a read through its summary finds, so every message the
// other verbs read from the input is in the output.
#include <cstdint>
#include <string>
#include <vector>

#include "ntvarm/mcap/compression.hpp"
#include "ntvarm/mcap/reader.hpp"

namespace ntvarm::mcap {

struct RecoverOptions {
  Compression compression = Compression::kZstd;
  std::uint64_t chunk_size = 1024 * 1024;
  bool sync = true;  // fdatasync the output before returning
};

struct RecoverReport {
  std::uint64_t messages = 0;
  std::uint64_t chunks = 0;   // intact chunks read from the input
  std::vector<Issue> issues;  // what was wrong with the input
};

// Throws std::runtime_error if `input` is not MCAP at all, `output` cannot be written, or `output` is the
// input file (under any path or link).
RecoverReport recover(const std::string& input, const std::string& output, RecoverOptions options = {});

}  // namespace ntvarm::mcap
