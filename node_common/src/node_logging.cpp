#include "ntvarm/node/node_logging.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <cstdlib>
#include <stdexcept>

namespace ntvarm {

void setup_node_logging(const std::string& node_name, const std::string& level) {
  auto logger = spdlog::stderr_color_mt(node_name);
  logger->set_pattern("[%H:%M:%S.%e] [" + node_name + "] [%l] %v");
  logger->set_level(spdlog::level::from_str(level));
  spdlog::set_default_logger(logger);
}

unsigned domain_from_environment(unsigned fallback) {
  const char* env = std::getenv("NTVARM_DOMAIN_ID");
  if (!env || !*env) return fallback;
  char* end = nullptr;
  const unsigned long v = std::strtoul(env, &end, 10);
  if (*end != '\0' || v > 230) throw std::invalid_argument("NTVARM_DOMAIN_ID must be an integer in 0..230");
  return static_cast<unsigned>(v);
}

}  // namespace ntvarm
