#include "ntvarm/transport/topic.hpp"

#include <dds/dds.h>

namespace ntvarm::transport::detail {

HandlePtr create_topic(const Participant& participant, const dds_topic_descriptor_t& descriptor,
                       const std::string& name) {
  return adopt(dds_create_topic(participant.handle()->entity(), &descriptor, name.c_str(), nullptr, nullptr),
               "create_topic '" + name + "' of type " + descriptor.m_typename, {participant.handle()});
}

}  // namespace ntvarm::transport::detail
