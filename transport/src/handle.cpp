#include "ntvarm/transport/handle.hpp"

#include <dds/dds.h>

#include "ntvarm/transport/error.hpp"

namespace ntvarm::transport::detail {

Handle::Handle(std::int32_t entity, std::vector<std::shared_ptr<const Handle>> keep_alive)
    : entity_(entity), keep_alive_(std::move(keep_alive)) {}

// The result is ignored: the entity may already be gone with a parent deleted explicitly (a Domain), and a
// destructor has no one to report to.
Handle::~Handle() { dds_delete(entity_); }

HandlePtr adopt(std::int32_t create_result, std::string_view operation, std::vector<HandlePtr> keep_alive) {
  check_return(create_result, operation);
  return std::make_shared<const Handle>(create_result, std::move(keep_alive));
}

}  // namespace ntvarm::transport::detail
