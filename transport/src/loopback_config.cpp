#include "ntvarm/transport/loopback_config.hpp"

#include <unistd.h>

#include <cstdlib>
#include <stdexcept>
#include <string>

namespace ntvarm::transport {

std::string loopback_config(int max_participants) {
  if (max_participants < 1 || max_participants > 120) {
    throw std::invalid_argument("loopback_config: max_participants must be in 1..120, got " +
                                std::to_string(max_participants));
  }
  // Domain Id="any": the configuration applies to whatever domain id it is created for.
  return "<CycloneDDS><Domain Id=\"any\">"
         "<General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces>"
         "<AllowMulticast>false</AllowMulticast></General>"
         "<Discovery><ParticipantIndex>auto</ParticipantIndex>"
         "<MaxAutoParticipantIndex>" +
         std::to_string(max_participants - 1) +
         "</MaxAutoParticipantIndex>"
         "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery>"
         "<SharedMemory><Enable>false</Enable></SharedMemory>"
         "</Domain></CycloneDDS>";
}

int test_domain_id() {
  constexpr int kMaxDomain = 230;  // 7400 + 250 * 230 + participant ports stays below 65536
  if (const char* env = std::getenv("NTVARM_DOMAIN_ID"); env != nullptr && *env != '\0') {
    char* end = nullptr;
    const long id = std::strtol(env, &end, 10);
    if (*end != '\0' || id < 0 || id > kMaxDomain) {
      throw std::invalid_argument("NTVARM_DOMAIN_ID must be an integer in 0..230, got '" + std::string(env) +
                                  "'");
    }
    return static_cast<int>(id);
  }
  // Domain 0 is left to real runs.
  return 1 + static_cast<int>(getpid() % kMaxDomain);
}

}  // namespace ntvarm::transport
