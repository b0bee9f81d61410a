#include "ntvarm/transport/security.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <utility>

#ifndef NTVARM_DDS_SECURITY_PLUGIN_DIR
#define NTVARM_DDS_SECURITY_PLUGIN_DIR ""
#endif

namespace ntvarm::transport {

namespace fs = std::filesystem;

namespace {

void require_file(const std::string& path, const char* what) {
  if (path.empty()) throw std::invalid_argument(std::string("security: no ") + what + " file given");
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    throw std::invalid_argument(std::string("security: ") + what + " " + path +
                                " is missing (make the files with `ntv security init DIR`)");
  }
  if (!std::ifstream(path))
    throw std::invalid_argument(std::string("security: cannot read ") + what + " " + path);
}

std::string absolute(const std::string& path) { return fs::absolute(path).lexically_normal().string(); }

}  // namespace

SecurityFiles SecurityFiles::for_identity(const std::string& dir, const std::string& name) {
  if (name.empty() || name.find_first_of("/,|=\\") != std::string::npos) {
    throw std::invalid_argument("security: identity name '" + name +
                                "' is empty or contains one of / , | = \\");
  }
  const fs::path root = fs::absolute(dir).lexically_normal();
  const fs::path id = root / "identities" / name;
  SecurityFiles f;
  f.identity_ca = (root / "ca.pem").string();
  f.permissions_ca = f.identity_ca;
  f.governance = (root / "governance.p7s").string();
  f.identity_certificate = (id / "cert.pem").string();
  f.private_key = (id / "key.pem").string();
  f.permissions = (id / "permissions.p7s").string();
  return f;
}

void SecurityFiles::check() const {
  require_file(identity_ca, "identity CA certificate");
  require_file(identity_certificate, "identity certificate");
  require_file(private_key, "private key");
  require_file(permissions_ca, "permissions CA certificate");
  require_file(governance, "governance document");
  require_file(permissions, "permissions document");
}

std::string security_plugin_dir() {
  if (const char* env = std::getenv("NTVARM_DDS_SECURITY_PLUGIN_DIR"); env != nullptr && *env != '\0')
    return env;
  return NTVARM_DDS_SECURITY_PLUGIN_DIR;
}

std::vector<std::pair<std::string, std::string>> security_properties(const SecurityFiles& files) {
  files.check();
  const std::string dir = security_plugin_dir();
  // Cyclone dlopens the plugins by name; a full path avoids depending on the loader's search path (Debian
  // keeps them outside it).
  const auto plugin = [&](const char* stem) {
    const std::string path = dir.empty() ? std::string(stem) : dir + "/lib" + stem + ".so";
    if (!dir.empty()) require_file(path, "DDS Security plugin");
    return path;
  };
  const auto file = [](const std::string& path) { return "file:" + absolute(path); };
  return {
      {"dds.sec.auth.library.path", plugin("dds_security_auth")},
      {"dds.sec.auth.library.init", "init_authentication"},
      {"dds.sec.auth.library.finalize", "finalize_authentication"},
      {"dds.sec.crypto.library.path", plugin("dds_security_crypto")},
      {"dds.sec.crypto.library.init", "init_crypto"},
      {"dds.sec.crypto.library.finalize", "finalize_crypto"},
      {"dds.sec.access.library.path", plugin("dds_security_ac")},
      {"dds.sec.access.library.init", "init_access_control"},
      {"dds.sec.access.library.finalize", "finalize_access_control"},
      {"dds.sec.auth.identity_ca", file(files.identity_ca)},
      {"dds.sec.auth.identity_certificate", file(files.identity_certificate)},
      {"dds.sec.auth.private_key", file(files.private_key)},
      {"dds.sec.access.permissions_ca", file(files.permissions_ca)},
      {"dds.sec.access.governance", file(files.governance)},
      {"dds.sec.access.permissions", file(files.permissions)},
  };
}

}  // namespace ntvarm::transport
