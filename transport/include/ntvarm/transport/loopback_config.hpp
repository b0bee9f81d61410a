#pragma once

#include <string>

namespace ntvarm::transport {

// Cyclone DDS XML configuration that keeps all traffic on the loopback interface: interface lo, no multicast
// (lo has no multicast flag), unicast discovery of 127.0.0.1, automatic participant indices up to
// max_participants - 1 (every participant on the host needs its own index), shared memory off.
std::string loopback_config(int max_participants = 24);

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
