#pragma once

#include <string>

namespace ntvarm::transport {

// Cyclone DDS XML configuration that keeps all traffic on the loopback interface: interface lo, no multicast
// (lo has no multicast flag), unicast discovery of 127.0.0.1, automatic participant indices up to
// max_participants - 1 (every participant on the host needs its own index), shared memory off.
std::string loopback_config(int max_participants = 24);

// Domain id for tests: NTVARM_DOMAIN_ID when set (0..230, else std::invalid_argument), otherwise derived from
// the process id (1..230) so test processes that ctest runs in parallel do not see each other. Ports are
// 7400 + 250 * domain, which caps the id at 230.
int test_domain_id();

}  // namespace ntvarm::transport
