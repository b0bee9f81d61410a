#include "ntvarm/transport/participant.hpp"

#include <dds/dds.h>

#include <string>
#include <utility>

#include "dds_qos.hpp"
#include "ntvarm/transport/error.hpp"
#include "ntvarm/transport/loopback_config.hpp"

namespace ntvarm::transport {

namespace {

detail::QosPtr participant_qos(const ParticipantSettings& settings) {
  detail::QosPtr qos(dds_create_qos());
  if (!settings.node_name.empty()) {
    dds_qset_entity_name(qos.get(), settings.node_name.c_str());
    const std::string user_data = kNodeUserDataPrefix + settings.node_name;
    dds_qset_userdata(qos.get(), user_data.data(), user_data.size());
  }
  if (settings.security) {
    for (const auto& [name, value] : security_properties(*settings.security)) {
      dds_qset_prop(qos.get(), name.c_str(), value.c_str());
    }
  }
  return qos;
}

std::string create_what(std::uint32_t domain_id, const ParticipantSettings& settings) {
  std::string what = "create_participant on domain " + std::to_string(domain_id);
  if (settings.security) {
    what += " with DDS Security (identity " + settings.security->identity_certificate + ", permissions " +
            settings.security->permissions +
            ": is the identity signed by the CA and its permissions for it, "
            "and does the governance cover the domain? The Cyclone log says which)";
  }
  return what;
}

}  // namespace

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

Participant::Participant(std::uint32_t domain_id, const ParticipantSettings& settings)
    : handle_(detail::adopt(dds_create_participant(domain_id, participant_qos(settings).get(), nullptr),
                            create_what(domain_id, settings))),
      domain_id_(domain_id),
      run_partition_(transport::run_partition(settings.run_id)) {}

Participant::Participant(const Domain& domain, const ParticipantSettings& settings)
    : handle_(detail::adopt(dds_create_participant(domain.id(), participant_qos(settings).get(), nullptr),
                            create_what(domain.id(), settings), {domain.handle()})),
      domain_id_(domain.id()),
      run_partition_(transport::run_partition(settings.run_id)) {}

ParticipantSettings node_settings(const std::string& node_name, const std::string& security_dir) {
  ParticipantSettings s;
  s.node_name = node_name;
  if (!security_dir.empty()) {
    s.security = SecurityFiles::for_identity(security_dir, node_name);
    s.security->check();
  }
  return s;
}

namespace {

// The domain at the highest participant index whose ports are free (creating it binds them). Not the top
// index: Cyclone's unicast discovery probes the peer ports of indices 0 .. max - 2 only, so a participant at
// max - 1 that starts first is found only by its periodic announcement, seconds later (measured: 7.6 s).
// The ports are tried first because Cyclone logs an error for each index it cannot bind.
Domain observer_domain(std::uint32_t domain_id) {
  for (int index = kLoopbackParticipants - 2; index > 0; --index) {
    const int discovery_port = loopback_discovery_port(domain_id, index);
    if (!udp_port_free(discovery_port) || !udp_port_free(discovery_port + 1)) continue;
    try {
      return Domain(domain_id, loopback_config(kLoopbackParticipants, index));
    } catch (const DdsError&) {
      // taken by another process in between: the next one down
    }
  }
  return Domain(domain_id, loopback_config());  // every one taken: the lowest free index
}

}  // namespace

Participant node_participant(std::uint32_t domain_id, bool loopback, TopicRemap remap,
                             const ParticipantSettings& settings) {
  Participant participant = !loopback           ? Participant(domain_id, settings)
                            : settings.observer ? Participant(observer_domain(domain_id), settings)
                                                : Participant(Domain(domain_id, loopback_config()), settings);
  participant.set_topic_remap(std::move(remap));
  if (loopback) participant.set_never_blocking_depth(kLoopbackNeverBlockingDepth);
  return participant;
}

std::string run_partition(const std::string& run_id) {
  return run_id.empty() ? "" : kRunPartitionPrefix + run_id;
}

QosProfile Participant::in_run(const QosProfile& qos) const {
  if (qos.all_runs || !qos.partitions.empty() || run_partition_.empty()) return qos;
  return qos.in_partitions({run_partition_});
}

}  // namespace ntvarm::transport
