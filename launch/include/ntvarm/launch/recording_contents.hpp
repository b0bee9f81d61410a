// What a run's recording holds on the loop's topics, judged from the samples themselves rather than from
// the nodes' counters: each JointState carries the plant step it belongs to and each JointCommand its
// source's sequence number (increasing by one per command sent), so a lost, duplicated or reordered sample
// shows as a gap, a repeat or a step back in those numbers.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace ntvarm::launch {

/// For every JointState channel: per robot {"samples", "first_step", "last_step", "missing", "repeated"}
/// (missing: steps in [first, last] never recorded; repeated: samples beyond one per step), and for every
/// JointCommand channel: per robot and source {"samples", "first_sequence", "last_sequence", "missing",
/// "repeated"}. "undecodable" counts samples that do not decode as their type. Topics with several
/// writers of one step (a wire repeating a held state, flagged stale) count those as repeated.
/// Throws std::runtime_error when the file cannot be opened as MCAP.
nlohmann::json recording_contents(const std::string& mcap_path);

}  // namespace ntvarm::launch
