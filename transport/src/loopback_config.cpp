#include "ntvarm/transport/loopback_config.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <sys/file.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <map>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>

namespace ntvarm::transport {

std::string loopback_config(int max_participants, std::optional<int> participant_index) {
  if (max_participants < 1 || max_participants > 120) {
    throw std::invalid_argument("loopback_config: max_participants must be in 1..120, got " +
                                std::to_string(max_participants));
  }
  if (participant_index && (*participant_index < 0 || *participant_index >= max_participants)) {
    throw std::invalid_argument("loopback_config: participant_index must be in 0.." +
                                std::to_string(max_participants - 1) + ", got " +
                                std::to_string(*participant_index));
  }
  const std::string index = participant_index ? std::to_string(*participant_index) : "auto";
  // Domain Id="any": the configuration applies to whatever domain id it is created for.
  return "<CycloneDDS><Domain Id=\"any\">"
         "<General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces>"
         "<AllowMulticast>false</AllowMulticast></General>"
         "<Discovery><ParticipantIndex>" +
         index +
         "</ParticipantIndex>"
         "<MaxAutoParticipantIndex>" +
         std::to_string(max_participants - 1) +
         "</MaxAutoParticipantIndex>"
         "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery>"
         "<SharedMemory><Enable>false</Enable></SharedMemory>"
         "<Internal><Watermarks><WhcHigh>" +
         std::to_string(kLoopbackWriterHighWaterBytes) + "B</WhcHigh><WhcHighInit>" +
         std::to_string(kLoopbackWriterHighWaterBytes) +
         "B</WhcHighInit></Watermarks></Internal>"
         "</Domain></CycloneDDS>";
}

namespace {

constexpr int kMaxDomain = 230;  // 7400 + 250 * 230 + participant ports stays below 65536

std::optional<int> domain_from_environment() {
  const char* env = std::getenv("NTVARM_DOMAIN_ID");
  if (env == nullptr || *env == '\0') return std::nullopt;
  char* end = nullptr;
  const long id = std::strtol(env, &end, 10);
  if (*end != '\0' || id < 0 || id > kMaxDomain) {
    throw std::invalid_argument("NTVARM_DOMAIN_ID must be an integer in 0..230, got '" + std::string(env) +
                                "'");
  }
  return static_cast<int>(id);
}

std::string lock_folder() {
  const char* tmp = std::getenv("TMPDIR");
  const std::string base = tmp != nullptr && *tmp != '\0' ? tmp : "/tmp";
  return base + "/ntvarm-test-domains";
}

// Takes the lock of `domain`; the descriptor stays open (and the lock held) until the process ends.
bool try_hold(const std::string& folder, int domain) {
  const std::string path = folder + "/" + std::to_string(domain) + ".lock";
  const int fd = ::open(path.c_str(), O_RDONLY | O_CREAT | O_CLOEXEC, 0666);
  if (fd < 0) return false;
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    return false;
  }
  return true;
}

}  // namespace

bool udp_port_free(int port) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return false;
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_ANY);
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  const bool bound = ::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0;
  ::close(fd);
  return bound;
}

int test_domain_id(int slot) {
  if (const std::optional<int> id = domain_from_environment()) return (*id + 37 * slot) % (kMaxDomain + 1);
  // One process-wide table, because the locks are process-wide too: a slot keeps its domain.
  static std::mutex mutex;
  static std::map<int, int> held;
  const std::lock_guard<std::mutex> lock(mutex);
  if (const auto it = held.find(slot); it != held.end()) return it->second;
  const std::string folder = lock_folder();
  ::mkdir(folder.c_str(), 0777);   // may exist; an unusable folder shows as no domain held below
  ::chmod(folder.c_str(), 01777);  // shared by every user's tests, like /tmp
  const int start = static_cast<int>(getpid() % kMaxDomain);
  for (int i = 0; i < kMaxDomain; ++i) {
    const int domain = 1 + (start + i) % kMaxDomain;
    bool taken = false;
    for (const auto& [s, d] : held) taken = taken || d == domain;
    if (!taken && try_hold(folder, domain)) {
      held[slot] = domain;
      return domain;
    }
  }
  throw std::runtime_error(
      "test_domain_id: every domain in 1..230 is held by another test process (locks in " + folder + ")");
}

}  // namespace ntvarm::transport
