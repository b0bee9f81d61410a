#pragma once

#include <dds/dds.h>

#include <memory>

#include "ntvarm/transport/qos.hpp"

namespace ntvarm::transport::detail {

struct QosDeleter {
  void operator()(dds_qos_t* q) const noexcept { dds_delete_qos(q); }
};
using QosPtr = std::unique_ptr<dds_qos_t, QosDeleter>;

// Reader/writer QoS; throws std::invalid_argument for an invalid profile (depth < 1 with keep_last).
QosPtr endpoint_qos(const QosProfile& profile);
// Publisher/subscriber QoS: the partitions.
QosPtr group_qos(const QosProfile& profile);

}  // namespace ntvarm::transport::detail
