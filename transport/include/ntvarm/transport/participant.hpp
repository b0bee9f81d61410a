#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include "ntvarm/transport/handle.hpp"
#include "ntvarm/transport/qos.hpp"
#include "ntvarm/transport/security.hpp"
#include "ntvarm/transport/topic_remap.hpp"

namespace ntvarm::transport {

// A DDS domain created in this process with an explicit XML configuration (dds_create_domain). Participants
// made from it share that configuration. Deleting the domain deletes every participant in it, so keep it
// alive while they are used (a Participant made from it does so).
class Domain {
 public:
  // Throws DdsError when the configuration is invalid or the domain already exists in this process.
  Domain(std::uint32_t domain_id, const std::string& config_xml);

  Domain(const Domain&) = delete;
  Domain& operator=(const Domain&) = delete;
  Domain(Domain&&) noexcept = default;
  Domain& operator=(Domain&&) noexcept = default;

  std::uint32_t id() const noexcept { return id_; }
  const detail::HandlePtr& handle() const noexcept { return handle_; }

 private:
  detail::HandlePtr handle_;
  std::uint32_t id_;
};

// The prefix of the user data by which a node's participant announces its node name.
inline constexpr const char* kNodeUserDataPrefix = "ntvarm.node=";

// How a participant presents itself: the node name it announces in discovery (its entity name and its
// user data "ntvarm.node=NAME", which ParticipantMonitor reads back), and DDS Security if wanted.
struct ParticipantSettings {
  std::string node_name;                  // empty: announce nothing
  std::optional<SecurityFiles> security;  // empty: no DDS Security
  // A node that only listens to the loop (recorder, estimator). On loopback it takes the highest free
  // participant index: a writer sends to its readers' ports in ascending order, so the loop's own readers
  // get each sample before the observers' copies are sent.
  bool observer = false;
  // The run this participant belongs to (the launcher's run id): its endpoints live in the partition
  // run_partition(run_id) unless they say otherwise (QosProfile::all_runs); empty: the default partition.
  std::string run_id;
};

/// The DDS partition of a run's loop traffic: kRunPartitionPrefix + run_id ("" for no run).
inline constexpr const char* kRunPartitionPrefix = "ntvarm.run.";
std::string run_partition(const std::string& run_id);

inline ParticipantSettings as_observer(ParticipantSettings settings) {
  settings.observer = true;
  return settings;
}

/// A node's settings from its command line: announce `node_name`; with `security_dir` non-empty (a folder
/// made by `ntv security init`) use the identity of that name from it, its files checked now
/// (std::invalid_argument naming a missing one).
ParticipantSettings node_settings(const std::string& node_name, const std::string& security_dir);

// A domain participant; the parent of topics, writers, readers and waitsets (which keep it alive). Move-only;
// the entity is deleted when the last object using it goes.
class Participant {
 public:
  // Joins the domain with Cyclone's default configuration (CYCLONEDDS_URI), or with that of a Domain object
  // already created in this process.
  explicit Participant(std::uint32_t domain_id);
  // Creates the domain with config_xml first (see Domain); throws if it already exists in this process.
  Participant(std::uint32_t domain_id, const std::string& config_xml);
  explicit Participant(const Domain& domain);
  // The same, announcing a node name and/or with DDS Security (throws std::invalid_argument naming a missing
  // security file, DdsError when Cyclone refuses the identity or its permissions).
  Participant(std::uint32_t domain_id, const ParticipantSettings& settings);
  Participant(const Domain& domain, const ParticipantSettings& settings);
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;
  Participant(Participant&&) noexcept = default;
  Participant& operator=(Participant&&) noexcept = default;

  std::uint32_t domain_id() const noexcept { return domain_id_; }
  // Topics made from this participant afterwards resolve their names through `remap` (see TopicRemap).
  void set_topic_remap(TopicRemap remap) { remap_ = std::move(remap); }
  const TopicRemap& topic_remap() const noexcept { return remap_; }
  // Endpoints made afterwards without partitions of their own go to this partition (see
  // ParticipantSettings::run_id); empty: the default partition.
  void set_run_partition(std::string partition) { run_partition_ = std::move(partition); }
  const std::string& run_partition() const noexcept { return run_partition_; }
  // The endpoint QoS with the run's partition applied (see QosProfile::all_runs).
  QosProfile in_run(const QosProfile& qos) const;
  // QosProfile::never_blocking with the deepest history this participant's domain lets a writer keep
  // without ever waiting: kLoopbackNeverBlockingDepth on node_participant's loopback configuration (whose
  // high-water mark is raised for it), 64 on Cyclone's default one.
  QosProfile never_blocking() const { return QosProfile::never_blocking(never_blocking_depth_); }
  void set_never_blocking_depth(std::int32_t depth) { never_blocking_depth_ = depth; }
  // For the library's own use (creating child entities).
  const detail::HandlePtr& handle() const noexcept { return handle_; }

 private:
  detail::HandlePtr handle_;
  std::uint32_t domain_id_;
  TopicRemap remap_;
  std::string run_partition_;
  std::int32_t never_blocking_depth_ = 64;
};

/// The participant every node makes: on the loopback-only configuration (loopback_config(); an observer's
/// at the highest free participant index) or, for runs across hosts, on Cyclone's default one
/// (CYCLONEDDS_URI); its topics renamed by `remap`; announcing `settings.node_name` and secured with
/// `settings.security` when given.
Participant node_participant(std::uint32_t domain_id, bool loopback, TopicRemap remap = {},
                             const ParticipantSettings& settings = {});

}  // namespace ntvarm::transport
