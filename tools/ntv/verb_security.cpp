// ntv security init DIR [--extra-identity NAME:ROLE ...] [--no-defaults] [--domains MIN-MAX] [--days N]
// [--force]: the project's DDS Security folder (certificate authority, one identity per node, signed
// governance and permissions). See ntvarm/security/security_dir.hpp and security_policy.hpp.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "ntvarm/security/security_dir.hpp"
#include "verbs.hpp"

namespace ntvarm::cli {

namespace {

namespace sec = ntvarm::security;

constexpr const char* kInitHelp =
    R"(Makes DIR for DDS Security (nodes take --security DIR, a scenario `security: DIR`):
  DIR/ca.pem, ca_key.pem        the project CA (ECDSA P-256): signs identities and documents
  DIR/governance.xml, .p7s      governance: authenticated participants only, join access control,
                                discovery, liveliness and every topic's data encrypted
  DIR/identities/NAME/          per identity: cert.pem, key.pem (0600), permissions.xml, permissions.p7s
                                (signed by the CA), role
Identities: plant, controller, estimator, recorder, wire, launcher (each with the role of its name) and
any --extra-identity NAME:ROLE. Only role controller may write ntvarm/joint_command and
wire/ntvarm/joint_command, role wire also ntvarm/joint_command (it relays the controller's commands), only
plant ntvarm/joint_state, only wire wire/ntvarm/joint_state; readonly may only read ntvarm/node_status.
An existing DIR is never overwritten: missing identities are added with the existing CA, the rest kept;
--force makes everything anew (old identities stop working).)";

struct InitArgs {
  std::string dir;
  std::vector<std::string> extra;
  bool no_defaults = false, force = false;
  std::string domains = "0-230";
  int days = 3650;
};

sec::DomainRange parse_domains(const std::string& text) {
  const auto dash = text.find('-');
  try {
    std::size_t used = 0;
    sec::DomainRange r;
    if (dash == std::string::npos) {
      r.min = r.max = std::stoi(text, &used);
      if (used != text.size()) throw std::invalid_argument(text);
    } else {
      r.min = std::stoi(text.substr(0, dash), &used);
      if (used != dash) throw std::invalid_argument(text);
      const std::string rest = text.substr(dash + 1);
      r.max = std::stoi(rest, &used);
      if (used != rest.size()) throw std::invalid_argument(text);
    }
    return r;
  } catch (const std::logic_error&) {
    throw std::invalid_argument("--domains: expected MIN-MAX or one id, got '" + text + "'");
  }
}

int run_init(const InitArgs& a) {
  sec::InitOptions o;
  o.dir = a.dir;
  if (a.no_defaults) o.identities.clear();
  for (const std::string& spec : a.extra) o.identities.push_back(sec::parse_identity(spec));
  o.force = a.force;
  o.domains = parse_domains(a.domains);
  o.valid_days = a.days;
  const sec::InitReport r = sec::init_security_dir(o);
  std::printf("%s: %s CA", a.dir.c_str(), r.new_authority ? "new" : "existing");
  std::printf(", created %zu identities", r.created.size());
  for (std::size_t i = 0; i < r.created.size(); ++i)
    std::printf("%s%s", i ? ", " : " (", r.created[i].c_str());
  if (!r.created.empty()) std::printf(")");
  std::printf(", kept %zu\n", r.kept.size());
  return 0;
}

}  // namespace

Run add_security_verb(CLI::App& app) {
  CLI::App* security = app.add_subcommand("security", "DDS Security files for the node set");
  security->require_subcommand(1);
  CLI::App* init = security->add_subcommand("init", "make the CA, identities, governance and permissions");
  init->footer(kInitHelp);
  auto a = std::make_shared<InitArgs>();
  init->add_option("DIR", a->dir, "folder to make (or complete)")->required();
  init->add_option("--extra-identity", a->extra, "NAME:ROLE, another identity (repeatable)");
  init->add_flag("--no-defaults", a->no_defaults, "only the --extra-identity ones, not the node set's");
  init->add_option("--domains", a->domains, "DDS domain ids covered, MIN-MAX")->capture_default_str();
  init->add_option("--days", a->days, "validity of certificates and permissions [days]")
      ->capture_default_str();
  init->add_flag("--force", a->force, "make everything anew, replacing the CA");
  return [a] { return run_init(*a); };
}

}  // namespace ntvarm::cli
