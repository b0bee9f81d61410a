#pragma once

#include <string>
#include <string_view>

#include "ntvarm/msg/messages.hpp"
#include "ntvarm/transport/handle.hpp"
#include "ntvarm/transport/participant.hpp"

namespace ntvarm::transport {

namespace detail {
HandlePtr create_topic(const Participant& participant, const dds_topic_descriptor_t& descriptor,
                       const std::string& name);
}

// A named topic carrying message type T; the name goes through the participant's TopicRemap. Move-only.
template <msg::Message T>
class Topic {
 public:
  explicit Topic(const Participant& participant, std::string_view name = msg::MessageTraits<T>::default_topic)
      : name_(participant.topic_remap().resolve(name)), handle_(detail::create_topic(participant, msg::MessageTraits<T>::descriptor(), name_)) {}
  Topic(const Topic&) = delete;
  Topic& operator=(const Topic&) = delete;
  Topic(Topic&&) noexcept = default;
  Topic& operator=(Topic&&) noexcept = default;

  const std::string& name() const noexcept { return name_; }
  static constexpr std::string_view type_name() { return msg::MessageTraits<T>::type_name; }
  const detail::HandlePtr& handle() const noexcept { return handle_; }

 private:
  std::string name_;
  detail::HandlePtr handle_;
};

}  // namespace ntvarm::transport
