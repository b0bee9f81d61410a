#include "ntvarm/security/security_policy.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace ntvarm::security {

namespace {

constexpr Role kRoles[] = {Role::plant, Role::controller, Role::estimator, Role::recorder,
                           Role::wire,  Role::launcher,   Role::readonly};

std::string domains_xml(DomainRange d, const char* indent) {
  std::ostringstream os;
  os << indent << "<domains><id_range><min>" << d.min << "</min><max>" << d.max
     << "</max></id_range></domains>\n";
  return os.str();
}

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace

const char* role_name(Role role) {
  switch (role) {
    case Role::plant:
      return "plant";
    case Role::controller:
      return "controller";
    case Role::estimator:
      return "estimator";
    case Role::recorder:
      return "recorder";
    case Role::wire:
      return "wire";
    case Role::launcher:
      return "launcher";
    case Role::readonly:
      return "readonly";
  }
  return "?";
}

Role parse_role(const std::string& name) {
  for (Role r : kRoles) {
    if (name == role_name(r)) return r;
  }
  throw std::invalid_argument("unknown security role '" + name +
                              "' (plant, controller, estimator, recorder, wire, launcher, readonly)");
}

std::vector<Identity> default_identities() {
  return {{"plant", Role::plant},         {"controller", Role::controller},
          {"estimator", Role::estimator}, {"recorder", Role::recorder},
          {"wire", Role::wire},           {"launcher", Role::launcher}};
}

Identity parse_identity(const std::string& spec) {
  const auto colon = spec.find(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == spec.size()) {
    throw std::invalid_argument("identity '" + spec + "': expected NAME:ROLE");
  }
  Identity id{spec.substr(0, colon), parse_role(spec.substr(colon + 1))};
  // The name becomes a certificate CN and a folder: the subject parser of the access control plugin splits
  // on , / | and =, so none of those (nor anything unprintable) may be in it.
  const bool ok = id.name.size() <= 32 && std::all_of(id.name.begin(), id.name.end(), [](char c) {
                    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                           c == '_' || c == '-' || c == '.';
                  });
  if (!ok || id.name == "." || id.name == "..") {
    throw std::invalid_argument("identity '" + spec +
                                "': the name may only have letters, digits, _ - . (<= 32)");
  }
  return id;
}

const std::vector<ProtectedTopic>& protected_topics() {
  static const std::vector<ProtectedTopic> topics = {
      {"ntvarm/joint_command", {Role::controller, Role::wire}},
      {"wire/ntvarm/joint_command", {Role::controller}},
      {"ntvarm/joint_state", {Role::plant}},
      {"wire/ntvarm/joint_state", {Role::wire}},
  };
  return topics;
}

bool may_write(Role role, const std::string& topic) {
  if (role == Role::readonly) return false;
  for (const ProtectedTopic& p : protected_topics()) {
    if (p.topic == topic) return std::find(p.writers.begin(), p.writers.end(), role) != p.writers.end();
  }
  return true;
}

std::string governance_xml(DomainRange domains) {
  std::ostringstream os;
  os << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
        "<!-- ntvarm governance, made by `ntv security init`: see security_policy.hpp -->\n"
        "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"\n"
        "     xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/"
        "omg_shared_ca_governance.xsd\">\n"
        "  <domain_access_rules>\n"
        "    <domain_rule>\n"
     << domains_xml(domains, "      ")
     << "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
        "      <enable_join_access_control>true</enable_join_access_control>\n"
        "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
        "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
        "      <rtps_protection_kind>NONE</rtps_protection_kind>\n"
        "      <topic_access_rules>\n"
        "        <topic_rule>\n"
        "          <topic_expression>*</topic_expression>\n"
        "          <enable_discovery_protection>true</enable_discovery_protection>\n"
        "          <enable_liveliness_protection>true</enable_liveliness_protection>\n"
        "          <enable_read_access_control>true</enable_read_access_control>\n"
        "          <enable_write_access_control>true</enable_write_access_control>\n"
        "          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>\n"
        "          <data_protection_kind>ENCRYPT</data_protection_kind>\n"
        "        </topic_rule>\n"
        "      </topic_access_rules>\n"
        "    </domain_rule>\n"
        "  </domain_access_rules>\n"
        "</dds>\n";
  return os.str();
}

std::string permissions_xml(const std::string& grant_name, const std::string& subject, Role role,
                            DomainRange domains, const std::string& not_before,
                            const std::string& not_after) {
  std::ostringstream os;
  os << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
        "<!-- ntvarm permissions of '"
     << xml_escape(grant_name) << "' (role " << role_name(role)
     << "), made by `ntv security init`: see security_policy.hpp -->\n"
        "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\"\n"
        "     xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/"
        "omg_shared_ca_permissions.xsd\">\n"
        "  <permissions>\n"
        "    <grant name=\""
     << xml_escape(grant_name) << "\">\n"
     << "      <subject_name>" << xml_escape(subject) << "</subject_name>\n"
     << "      <validity><not_before>" << not_before << "</not_before><not_after>" << not_after
     << "</not_after></validity>\n";
  if (role == Role::readonly) {
    os << "      <allow_rule>\n"
       << domains_xml(domains, "        ")
       << "        <subscribe><topics><topic>ntvarm/node_status</topic></topics></subscribe>\n"
          "      </allow_rule>\n";
  } else {
    // Rules apply in order and the first whose topics match decides; Cyclone's check for creating a topic
    // takes the first rule matching it under publish or subscribe. So: reading everything first (every
    // topic can then be created), then the protected topics this role may not write denied for publishing,
    // then publishing everything else allowed.
    std::vector<std::string> denied;
    for (const ProtectedTopic& p : protected_topics()) {
      if (!may_write(role, p.topic)) denied.push_back(p.topic);
    }
    os << "      <allow_rule>\n"
       << domains_xml(domains, "        ")
       << "        <subscribe><topics><topic>*</topic></topics></subscribe>\n"
          "      </allow_rule>\n";
    if (!denied.empty()) {
      os << "      <deny_rule>\n" << domains_xml(domains, "        ") << "        <publish><topics>";
      for (const std::string& t : denied) os << "<topic>" << t << "</topic>";
      os << "</topics></publish>\n      </deny_rule>\n";
    }
    os << "      <allow_rule>\n"
       << domains_xml(domains, "        ")
       << "        <publish><topics><topic>*</topic></topics></publish>\n"
          "      </allow_rule>\n";
  }
  os << "      <default>DENY</default>\n"
        "    </grant>\n"
        "  </permissions>\n"
        "</dds>\n";
  return os.str();
}

}  // namespace ntvarm::security
