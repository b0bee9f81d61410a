#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace ntvarm::transport {

inline constexpr int kLoopbackParticipants = 24;

// A reliable writer's history on the loopback configuration may hold this many unacknowledged bytes before
// Cyclone makes a write wait (its high-water mark, WhcHigh, from the first write on: WhcHighInit). Cyclone's
// own default starts at 30 kB.
inline constexpr std::int64_t kLoopbackWriterHighWaterBytes = 4 * 1024 * 1024;
// The history of a never-blocking loop writer on the loopback configuration
// (Participant::never_blocking): a live reader, a recorder say, that is starved of CPU may fall this many
// samples behind and still get every one. The largest loop sample (a ParameterEstimate of 160 parameters,
// about 1.4 kB of CDR) times this stays below the high-water mark, so such a writer never waits even for a
// dead reader.
inline constexpr std::int32_t kLoopbackNeverBlockingDepth = 2048;
static_assert(kLoopbackNeverBlockingDepth * 1500LL < kLoopbackWriterHighWaterBytes);

// Cyclone DDS XML configuration that keeps all traffic on the loopback interface: interface lo, no multicast
// (lo has no multicast flag), unicast discovery of 127.0.0.1, shared memory off, writers' high-water mark
// kLoopbackWriterHighWaterBytes. The participant index is
// the lowest free one, or `participant_index` (0 .. max_participants - 1; domain creation fails when its
// ports are taken). Cyclone sends a new participant's announcements to the ports of indices 0 ..
// max_participants - 2: a participant at the top index is found late by those that start after it.
std::string loopback_config(int max_participants = kLoopbackParticipants,
                            std::optional<int> participant_index = std::nullopt);

// The unicast discovery port of a participant index (Cyclone's default port mapping: 7400 + 250 domain + 10
// + 2 index); its unicast data port is the next one.
constexpr int loopback_discovery_port(std::uint32_t domain_id, int participant_index) {
  return 7400 + 250 * static_cast<int>(domain_id) + 10 + 2 * participant_index;
}

// Whether a UDP port of this host is free: bound by no one (checked by binding it for a moment).
bool udp_port_free(int port);

// Domain ids for tests. Each `slot` (a test's own numbering of the domains it needs, 0 for the first) gets a
// domain of its own for the life of the process: with NTVARM_DOMAIN_ID set (0..230, else
// std::invalid_argument), that id for slot 0 and (id + 37 * slot) % 231 for the others; otherwise a domain in
// 1..230 (0 is left to real runs) that no other test process holds. Holding one is an exclusive flock on
// $TMPDIR/ntvarm-test-domains/<id>.lock, kept until the process ends (the kernel releases it even after a
// crash), so test processes that ctest runs in parallel never share a domain. The search starts at a
// pid-derived id. Ports are 7400 + 250 * domain, which caps the id at 230. Throws std::runtime_error when
// every domain is held.
int test_domain_id(int slot = 0);

}  // namespace ntvarm::transport
