#include "ntvarm/msg/idl_text.hpp"

#include <array>
#include <stdexcept>
#include <string>

namespace ntvarm::msg {
namespace detail {
extern const std::string_view kIdlText;
}

namespace {
constexpr std::string_view kModulePrefix = "ntvarm::msg::";
constexpr std::array<std::string_view, 12> kTypeNames = {
    "ntvarm::msg::JointState",        "ntvarm::msg::JointCommand",     "ntvarm::msg::Reference",
    "ntvarm::msg::ParameterEstimate", "ntvarm::msg::ControllerSelect", "ntvarm::msg::ControllerStatus",
    "ntvarm::msg::PlantEvent",        "ntvarm::msg::PlantStatus",      "ntvarm::msg::NodeStatus",
    "ntvarm::msg::SimControl",        "ntvarm::msg::WireControl",      "ntvarm::msg::WireStatus",
};
}  // namespace

std::string_view idl_text() { return detail::kIdlText; }

std::span<const std::string_view> type_names() { return kTypeNames; }

std::string_view idl_text_for(std::string_view type_name) {
  const std::string_view short_name =
      type_name.starts_with(kModulePrefix) ? type_name.substr(kModulePrefix.size()) : type_name;
  for (const std::string_view known : kTypeNames) {
    if (known.substr(kModulePrefix.size()) == short_name) return detail::kIdlText;
  }
  throw std::invalid_argument("ntvarm.idl defines no type named '" + std::string(type_name) + "'");
}

}  // namespace ntvarm::msg
