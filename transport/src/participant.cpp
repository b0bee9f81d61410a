#include "ntvarm/transport/participant.hpp"

#include <dds/dds.h>

#include <string>
#include <utility>

#include "ntvarm/transport/error.hpp"
#include "ntvarm/transport/loopback_config.hpp"

namespace ntvarm::transport {

Domain::Domain(std::uint32_t domain_id, const std::string& config_xml)
    : handle_(detail::adopt(dds_create_domain(domain_id, config_xml.c_str()),
                            "create_domain " + std::to_string(domain_id) +
                                " (invalid configuration, or the domain already exists in this process)")),
      id_(domain_id) {}

Participant::Participant(std::uint32_t domain_id)
    : handle_(detail::adopt(dds_create_participant(domain_id, nullptr, nullptr),
                            "create_participant on domain " + std::to_string(domain_id))),
      domain_id_(domain_id) {}

Participant::Participant(std::uint32_t domain_id, const std::string& config_xml)
    : Participant(Domain(domain_id, config_xml)) {}

Participant::Participant(const Domain& domain)
    : handle_(detail::adopt(dds_create_participant(domain.id(), nullptr, nullptr),
                            "create_participant on domain " + std::to_string(domain.id()),
                            {domain.handle()})),
      domain_id_(domain.id()) {}

Participant node_participant(std::uint32_t domain_id, bool loopback, TopicRemap remap) {
  Participant participant = loopback ? Participant(domain_id, loopback_config()) : Participant(domain_id);
  participant.set_topic_remap(std::move(remap));
  return participant;
}

}  // namespace ntvarm::transport
