// The project's DDS Security folder, made with OpenSSL (libcrypto): one certificate authority that signs
// both the identities and the governance/permissions documents, one identity per node.
//
//   DIR/ca.pem                 the project CA's certificate (identity CA and permissions CA), ECDSA P-256
//   DIR/ca_key.pem             its private key (mode 0600): needed to add identities later; keep it off the
//                              machines that only run nodes
//   DIR/governance.xml         the governance document, and signed by the CA (S/MIME):
//   DIR/governance.p7s
//   DIR/identities/NAME/cert.pem         certificate of NAME (CN=NAME,O=ntvarm), signed by the CA
//   DIR/identities/NAME/key.pem          its private key (mode 0600)
//   DIR/identities/NAME/permissions.xml  what NAME may publish/subscribe (by its role), and signed:
//   DIR/identities/NAME/permissions.p7s
//   DIR/identities/NAME/role             the role NAME was made with
#pragma once

#include <string>
#include <vector>

#include "ntvarm/security/security_policy.hpp"

namespace ntvarm::security {

struct InitOptions {
  std::string dir;
  std::vector<Identity> identities = default_identities();  // made if missing
  bool force = false;  // make everything anew (a new CA: every old identity stops working)
  DomainRange domains;
  int valid_days = 3650;
};

struct InitReport {
  bool new_authority = false;
  std::vector<std::string> created;  // identity names made now
  std::vector<std::string> kept;     // identity names that existed and were left as they were
};

/// Makes the folder. Without force an existing folder is never overwritten: the CA and the governance are
/// kept and only missing identities are added (signed by the existing CA), so running it twice changes
/// nothing. Throws std::runtime_error (OpenSSL's reason included) or std::invalid_argument.
InitReport init_security_dir(const InitOptions& options);

/// Checks that `signed_file` is S/MIME signed by the certificate in `ca_file` (as the access control plugin
/// does) and returns the signed text.
std::string verify_signed_document(const std::string& signed_file, const std::string& ca_file);

/// The subject of a PEM certificate file as the access control plugin prints it (RFC 2253).
std::string certificate_subject(const std::string& cert_file);

/// Whether `cert_file` is signed by (chains to) the CA in `ca_file`.
bool certificate_signed_by(const std::string& cert_file, const std::string& ca_file);

}  // namespace ntvarm::security
