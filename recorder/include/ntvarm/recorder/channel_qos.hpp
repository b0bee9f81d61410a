#pragma once
// The QoS of the recorded writer, kept in the MCAP channel metadata so play can offer the same QoS:
//   reliability = reliable | best_effort
//   durability  = volatile | transient_local
//   history     = keep_last | keep_all
//   depth       = <int >= 1>            (keep_last only meaningful)
//   partitions  = <comma-separated>     (absent or empty: the default partition)
//   type_name   = <DDS type name>
#include "ntvarm/mcap/records.hpp"
#include "ntvarm/transport/qos.hpp"

namespace ntvarm::recorder {

mcap::KeyValueMap qos_to_metadata(const transport::QosProfile& qos);
// Missing keys keep QosProfile's defaults (reliable, keep_last 1, volatile); an unrecognised value throws
// std::invalid_argument naming the key and value.
transport::QosProfile qos_from_metadata(const mcap::KeyValueMap& metadata);

}  // namespace ntvarm::recorder
