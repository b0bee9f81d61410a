// DDS Security (authentication, access control, encryption) for one participant, with the plugins that ship
// with Cyclone DDS. A participant made with a SecurityFiles value only talks to participants that prove an
// identity signed by the same certificate authority, and only on the topics its signed permissions allow.
#pragma once

#include <string>
#include <vector>

namespace ntvarm::transport {

// The files of one identity, absolute paths. `ntv security init DIR` writes them in the layout that
// for_identity() reads (see tools/ntv/verb_security.cpp).
struct SecurityFiles {
  std::string identity_ca;           // certificate of the authority that signs identities (PEM)
  std::string identity_certificate;  // this identity's certificate (PEM)
  std::string private_key;           // this identity's private key (PEM, not encrypted)
  std::string permissions_ca;        // certificate of the authority that signs governance and permissions
  std::string governance;            // S/MIME-signed governance document
  std::string permissions;           // S/MIME-signed permissions document of this identity

  /// The identity `name` of a folder made by `ntv security init`: DIR/ca.pem (both authorities),
  /// DIR/governance.p7s, DIR/identities/NAME/{cert.pem,key.pem,permissions.p7s}. Does not check the files.
  static SecurityFiles for_identity(const std::string& dir, const std::string& name);

  /// Throws std::invalid_argument naming the first file that is missing or not a readable regular file.
  void check() const;
};

// Where the plugin libraries are: NTVARM_DDS_SECURITY_PLUGIN_DIR if set, else the folder found at build time
// (Debian: /usr/lib/<arch>/libddsc0debian).
std::string security_plugin_dir();

// The participant QoS properties (name, value) that enable the three plugins with `files`. Checks the files
// and the plugins first (std::invalid_argument naming what is missing).
std::vector<std::pair<std::string, std::string>> security_properties(const SecurityFiles& files);

}  // namespace ntvarm::transport
