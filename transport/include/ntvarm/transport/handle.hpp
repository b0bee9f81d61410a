#pragma once

#include <cstdint>
#include <memory>
#include <string_view>
#include <vector>

namespace ntvarm::transport::detail {

// Owns one DDS entity (deleted with dds_delete) and keeps the entities it depends on (participant, topic,
// publisher, ...) alive for as long as it lives, so wrappers can be destroyed in any order.
class Handle {
 public:
  Handle(std::int32_t entity, std::vector<std::shared_ptr<const Handle>> keep_alive);
  ~Handle();
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;

  std::int32_t entity() const noexcept { return entity_; }

 private:
  std::int32_t entity_;
  std::vector<std::shared_ptr<const Handle>> keep_alive_;
};

using HandlePtr = std::shared_ptr<const Handle>;

// Takes ownership of the result of a dds_create_* call; throws DdsError(operation, rc) when it is an error.
HandlePtr adopt(std::int32_t create_result, std::string_view operation,
                std::vector<HandlePtr> keep_alive = {});

}  // namespace ntvarm::transport::detail
