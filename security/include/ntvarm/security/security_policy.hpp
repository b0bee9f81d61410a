// Who may do what on the bus when DDS Security is on: the roles of the node set and the governance and
// permissions documents (DDS Security 1.1, 9.4.1.2-3) that say so. Pure text, no OpenSSL, no DDS.
//
// Only a controller may write the plant's commands (ntvarm/joint_command) and the commands behind the wire
// (wire/ntvarm/joint_command). The wire node relays the controller's commands to the plant: it writes
// ntvarm/joint_command too (it is trusted as a relay, as it is trusted with the state) but not the commands
// behind it. Only the plant writes ntvarm/joint_state, and only the wire writes wire/ntvarm/joint_state (the
// plant's state as seen behind it). Every project role may read every topic and write the others (status,
// estimates, selections, events, run control); `readonly` may only read ntvarm/node_status.
#pragma once

#include <string>
#include <vector>

namespace ntvarm::security {

enum class Role { plant, controller, estimator, recorder, wire, launcher, readonly };

const char* role_name(Role role);
Role parse_role(const std::string& name);  // std::invalid_argument listing the roles

struct Identity {
  std::string name;  // the node's --name; the certificate's CN
  Role role;
};

/// One identity per node the launcher starts (plant, controller, estimator, recorder, wire) and the
/// launcher itself, each with the role of the same name.
std::vector<Identity> default_identities();
/// "NAME:ROLE" (e.g. "rogue:readonly", "controller2:controller"); std::invalid_argument when malformed.
Identity parse_identity(const std::string& spec);

struct DomainRange {
  int min = 0;
  int max = 230;
};

/// A topic only some roles may write, and those roles.
struct ProtectedTopic {
  std::string topic;
  std::vector<Role> writers;
};
const std::vector<ProtectedTopic>& protected_topics();
bool may_write(Role role, const std::string& topic);

/// The governance: no unauthenticated participants, join access control on, discovery and liveliness
/// encrypted, every topic read- and write-access controlled with data and metadata encrypted.
std::string governance_xml(DomainRange domains);

/// The permissions of one identity: `subject` is its certificate's subject (RFC 2253, as the access control
/// plugin prints it), valid from not_before to not_after ("YYYY-MM-DDTHH:MM:SS", UTC).
std::string permissions_xml(const std::string& grant_name, const std::string& subject, Role role,
                            DomainRange domains, const std::string& not_before, const std::string& not_after);

}  // namespace ntvarm::security
