// `ntv security init`'s library: the folder it makes is what the Cyclone plugins accept (documents signed by
// the CA as S/MIME, identities chaining to it, subjects matching the grants), it is idempotent, and the
// permissions say who may write the loop's topics.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>

#include "../support/child_process.hpp"
#include "ntvarm/security/security_dir.hpp"
#include "ntvarm/transport/participant.hpp"
#include "ntvarm/transport/security.hpp"

namespace ntvarm {
namespace {

namespace fs = std::filesystem;
namespace sec = security;

std::string fresh_dir(const std::string& name) {
  const std::string dir = testing::scratch_dir(name);
  fs::remove_all(dir);
  return dir;
}

std::string slurp(const fs::path& p) { return testing::read_file(p.string()); }

// S/MIME signs the canonical text, with CRLF line ends (RFC 5751 3.1.1): that is what verifying gives back.
std::string lf(std::string text) {
  text.erase(std::remove(text.begin(), text.end(), '\r'), text.end());
  return text;
}

TEST(SecurityFiles, InitMakesSignedDocumentsAndIdentitiesOfTheProjectCa) {
  const std::string dir = fresh_dir("sec_init");
  sec::InitOptions o;
  o.dir = dir;
  o.identities.push_back(sec::parse_identity("rogue:readonly"));
  const sec::InitReport r = sec::init_security_dir(o);
  EXPECT_TRUE(r.new_authority);
  EXPECT_EQ(r.created.size(), 7u);
  const std::string ca = dir + "/ca.pem";
  EXPECT_EQ(lf(sec::verify_signed_document(dir + "/governance.p7s", ca)), slurp(dir + "/governance.xml"));
  for (const char* name : {"plant", "controller", "estimator", "recorder", "wire", "launcher", "rogue"}) {
    SCOPED_TRACE(name);
    const fs::path id = fs::path(dir) / "identities" / name;
    const std::string permissions = slurp(id / "permissions.xml");
    EXPECT_EQ(lf(sec::verify_signed_document((id / "permissions.p7s").string(), ca)), permissions);
    EXPECT_TRUE(sec::certificate_signed_by((id / "cert.pem").string(), ca));
    // The grant names exactly the subject the access control plugin reads from the certificate.
    const std::string subject = sec::certificate_subject((id / "cert.pem").string());
    EXPECT_EQ(subject, std::string("CN=") + name + ",O=ntvarm");
    EXPECT_NE(permissions.find("<subject_name>" + subject + "</subject_name>"), std::string::npos);
    EXPECT_EQ(fs::status(id / "key.pem").permissions() & (fs::perms::group_all | fs::perms::others_all),
              fs::perms::none);
    EXPECT_NO_THROW(transport::SecurityFiles::for_identity(dir, name).check());
  }
  // A document signed by another authority is refused.
  const std::string other = fresh_dir("sec_other");
  sec::InitOptions oo;
  oo.dir = other;
  sec::init_security_dir(oo);
  EXPECT_THROW(sec::verify_signed_document(dir + "/governance.p7s", other + "/ca.pem"), std::runtime_error);
  EXPECT_FALSE(sec::certificate_signed_by(dir + "/identities/controller/cert.pem", other + "/ca.pem"));
}

TEST(SecurityFiles, InitIsIdempotentAddsMissingIdentitiesAndForceStartsAnew) {
  const std::string dir = fresh_dir("sec_idem");
  sec::InitOptions o;
  o.dir = dir;
  sec::init_security_dir(o);
  const std::string ca = slurp(dir + "/ca.pem"), cert = slurp(dir + "/identities/plant/cert.pem");
  sec::InitReport again = sec::init_security_dir(o);
  EXPECT_FALSE(again.new_authority);
  EXPECT_TRUE(again.created.empty());
  EXPECT_EQ(again.kept.size(), 6u);
  EXPECT_EQ(slurp(dir + "/ca.pem"), ca);
  EXPECT_EQ(slurp(dir + "/identities/plant/cert.pem"), cert);
  o.identities = {sec::parse_identity("controller2:controller")};
  const sec::InitReport added = sec::init_security_dir(o);
  ASSERT_EQ(added.created, std::vector<std::string>{"controller2"});
  EXPECT_TRUE(sec::certificate_signed_by(dir + "/identities/controller2/cert.pem", dir + "/ca.pem"));
  o.force = true;
  EXPECT_TRUE(sec::init_security_dir(o).new_authority);
  EXPECT_NE(slurp(dir + "/ca.pem"), ca);
  EXPECT_FALSE(fs::exists(dir + "/identities/plant")) << "--force keeps only the identities asked for";
}

TEST(SecurityFiles, PermissionsLetOnlyControllersCommandAndOnlyThePlantPublishState) {
  using sec::Role;
  EXPECT_TRUE(sec::may_write(Role::controller, "ntvarm/joint_command"));
  EXPECT_TRUE(sec::may_write(Role::controller, "wire/ntvarm/joint_command"));
  EXPECT_TRUE(sec::may_write(Role::wire, "ntvarm/joint_command"))
      << "the wire relays the controller's commands";
  EXPECT_FALSE(sec::may_write(Role::wire, "wire/ntvarm/joint_command"));
  EXPECT_TRUE(sec::may_write(Role::plant, "ntvarm/joint_state"));
  EXPECT_TRUE(sec::may_write(Role::wire, "wire/ntvarm/joint_state"));
  for (Role r : {Role::plant, Role::estimator, Role::recorder, Role::launcher, Role::readonly}) {
    EXPECT_FALSE(sec::may_write(r, "ntvarm/joint_command")) << sec::role_name(r);
  }
  for (Role r :
       {Role::controller, Role::estimator, Role::recorder, Role::wire, Role::launcher, Role::readonly}) {
    EXPECT_FALSE(sec::may_write(r, "ntvarm/joint_state")) << sec::role_name(r);
  }
  // The document (the first rule that matches decides): reading everything, then the denied topics in a
  // deny_rule, then publishing everything else; no rule before the deny_rule allows publishing.
  const std::string xml = sec::permissions_xml("estimator", "CN=estimator,O=ntvarm", Role::estimator,
                                               {0, 230}, "2026-01-01T00:00:00", "2036-01-01T00:00:00");
  const auto deny = xml.find("<deny_rule>"), deny_end = xml.find("</deny_rule>");
  const auto publish_all = xml.find("<publish><topics><topic>*</topic>");
  ASSERT_NE(deny, std::string::npos);
  ASSERT_NE(publish_all, std::string::npos);
  EXPECT_LT(deny_end, publish_all);
  EXPECT_EQ(xml.substr(0, deny).find("<publish>"), std::string::npos);
  const std::string denied = xml.substr(deny, deny_end - deny);
  for (const char* t : {"ntvarm/joint_command", "wire/ntvarm/joint_command", "ntvarm/joint_state",
                        "wire/ntvarm/joint_state"}) {
    EXPECT_NE(denied.find(std::string("<topic>") + t + "</topic>"), std::string::npos) << t;
  }
  const std::string readonly = sec::permissions_xml("r", "CN=r,O=ntvarm", Role::readonly, {0, 230},
                                                    "2026-01-01T00:00:00", "2036-01-01T00:00:00");
  EXPECT_EQ(readonly.find("<publish>"), std::string::npos);
}

TEST(SecurityFiles, BadInputIsRefusedWithTheReason) {
  EXPECT_THROW(sec::parse_identity("nocolon"), std::invalid_argument);
  EXPECT_THROW(sec::parse_identity("a/b:controller"), std::invalid_argument);
  EXPECT_THROW(sec::parse_identity("x:admin"), std::invalid_argument);
  const std::string dir = fresh_dir("sec_missing");
  sec::InitOptions o;
  o.dir = dir;
  sec::init_security_dir(o);
  fs::remove(dir + "/identities/wire/key.pem");
  try {
    transport::node_settings("wire", dir);
    FAIL() << "a missing key must be refused";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("private key"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("identities/wire/key.pem"), std::string::npos) << e.what();
  }
  EXPECT_THROW(transport::node_settings("nobody", dir), std::invalid_argument);
  // A folder with a CA certificate but no CA key is not silently replaced.
  fs::remove(dir + "/ca_key.pem");
  EXPECT_THROW(sec::init_security_dir(o), std::runtime_error);
}

}  // namespace
}  // namespace ntvarm
