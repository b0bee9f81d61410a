#pragma once

#include <span>
#include <string_view>

namespace ntvarm::msg {

// The full text of ntvarm.idl, as compiled into the messages. It is self-contained (no #include), so it can
// be stored as an MCAP schema with encoding "omgidl" for any of its types.
std::string_view idl_text();

// Fully qualified names ("ntvarm::msg::JointState", ...) of the top-level types (topics) in idl_text().
std::span<const std::string_view> type_names();

// The IDL text defining `type_name` (fully qualified, or the short name "JointState"); throws
// std::invalid_argument naming the type when ntvarm.idl does not define it.
std::string_view idl_text_for(std::string_view type_name);

}  // namespace ntvarm::msg
