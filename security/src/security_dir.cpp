#include "ntvarm/security/security_dir.hpp"

#include <openssl/bio.h>
#include <openssl/bn.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/rand.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>

#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace ntvarm::security {

namespace fs = std::filesystem;

namespace {

// RAII for the OpenSSL objects used here.
struct Free {
  void operator()(EVP_PKEY* p) const { EVP_PKEY_free(p); }
  void operator()(X509* p) const { X509_free(p); }
  void operator()(BIO* p) const { BIO_free_all(p); }
  void operator()(PKCS7* p) const { PKCS7_free(p); }
  void operator()(X509_EXTENSION* p) const { X509_EXTENSION_free(p); }
  void operator()(BIGNUM* p) const { BN_free(p); }
  void operator()(X509_STORE* p) const { X509_STORE_free(p); }
  void operator()(X509_STORE_CTX* p) const { X509_STORE_CTX_free(p); }
};
template <class T>
using Ptr = std::unique_ptr<T, Free>;

[[noreturn]] void fail(const std::string& what) {
  std::string reason;
  while (const unsigned long e = ERR_get_error()) {
    char buf[256];
    ERR_error_string_n(e, buf, sizeof buf);
    reason += std::string(reason.empty() ? "" : "; ") + buf;
  }
  throw std::runtime_error("security: " + what + (reason.empty() ? "" : " (" + reason + ")"));
}

template <class T>
T* check(T* p, const std::string& what) {
  if (p == nullptr) fail(what);
  return p;
}
void check(int ok, const std::string& what) {
  if (ok != 1) fail(what);
}

std::string read_bio(BIO* bio) {
  char* data = nullptr;
  const long n = BIO_get_mem_data(bio, &data);
  return std::string(data, static_cast<std::size_t>(n));
}

void write_file(const fs::path& path, const std::string& text, bool secret) {
  fs::create_directories(path.parent_path());
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (secret)
      fs::permissions(path, fs::perms::owner_read | fs::perms::owner_write, fs::perm_options::replace);
    out << text;
    if (!out) throw std::runtime_error("security: cannot write " + path.string());
  }
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("security: cannot read " + path.string());
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

Ptr<EVP_PKEY> new_key() {
  // ECDSA on P-256: one of the two key kinds (with RSA-2048) the authentication plugin accepts.
  return Ptr<EVP_PKEY>(check(EVP_PKEY_Q_keygen(nullptr, nullptr, "EC", "P-256"), "making an EC P-256 key"));
}

std::string key_pem(EVP_PKEY* key) {
  Ptr<BIO> bio(check(BIO_new(BIO_s_mem()), "BIO_new"));
  check(PEM_write_bio_PrivateKey(bio.get(), key, nullptr, nullptr, 0, nullptr, nullptr), "writing a key");
  return read_bio(bio.get());
}

std::string cert_pem(X509* cert) {
  Ptr<BIO> bio(check(BIO_new(BIO_s_mem()), "BIO_new"));
  check(PEM_write_bio_X509(bio.get(), cert), "writing a certificate");
  return read_bio(bio.get());
}

Ptr<X509> load_cert(const fs::path& path) {
  const std::string text = read_file(path);
  Ptr<BIO> bio(check(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())), "BIO_new_mem_buf"));
  return Ptr<X509>(
      check(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr), "reading " + path.string()));
}

Ptr<EVP_PKEY> load_key(const fs::path& path) {
  const std::string text = read_file(path);
  Ptr<BIO> bio(check(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())), "BIO_new_mem_buf"));
  return Ptr<EVP_PKEY>(
      check(PEM_read_bio_PrivateKey(bio.get(), nullptr, nullptr, nullptr), "reading " + path.string()));
}

void add_extension(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, issuer, cert, nullptr, nullptr, 0);
  Ptr<X509_EXTENSION> ext(check(X509V3_EXT_conf_nid(nullptr, &ctx, nid, value), "making an extension"));
  check(X509_add_ext(cert, ext.get(), -1), "adding an extension");
}

// A certificate for `common_name` (O=ntvarm) carrying `key`'s public key, signed by issuer/issuer_key (the
// certificate itself and `key` for the self-signed CA).
Ptr<X509> new_cert(const std::string& common_name, EVP_PKEY* key, X509* issuer, EVP_PKEY* issuer_key, bool ca,
                   int valid_days) {
  Ptr<X509> cert(check(X509_new(), "X509_new"));
  check(X509_set_version(cert.get(), 2), "X509_set_version");
  unsigned char serial[16];
  check(RAND_bytes(serial, sizeof serial), "RAND_bytes");
  serial[0] &= 0x7f;  // a positive serial number
  Ptr<BIGNUM> bn(check(BN_bin2bn(serial, sizeof serial, nullptr), "BN_bin2bn"));
  check(BN_to_ASN1_INTEGER(bn.get(), X509_get_serialNumber(cert.get())) != nullptr ? 1 : 0, "serial number");
  // Valid from a day ago, so a peer whose clock is a little behind accepts it.
  check(X509_gmtime_adj(X509_getm_notBefore(cert.get()), -86400) != nullptr ? 1 : 0, "notBefore");
  check(X509_gmtime_adj(X509_getm_notAfter(cert.get()), 86400L * valid_days) != nullptr ? 1 : 0, "notAfter");
  X509_NAME* name = X509_get_subject_name(cert.get());
  const auto add = [&](const char* field, const std::string& value) {
    check(X509_NAME_add_entry_by_txt(name, field, MBSTRING_ASC,
                                     reinterpret_cast<const unsigned char*>(value.c_str()), -1, -1, 0),
          "subject name");
  };
  add("O", "ntvarm");
  add("CN", common_name);
  check(X509_set_pubkey(cert.get(), key), "X509_set_pubkey");
  X509* signer = issuer != nullptr ? issuer : cert.get();
  check(X509_set_issuer_name(cert.get(), X509_get_subject_name(signer)), "issuer name");
  add_extension(cert.get(), signer, NID_basic_constraints, ca ? "critical,CA:TRUE" : "critical,CA:FALSE");
  add_extension(
      cert.get(), signer, NID_key_usage,
      ca ? "critical,keyCertSign,cRLSign,digitalSignature" : "critical,digitalSignature,keyAgreement");
  add_extension(cert.get(), signer, NID_subject_key_identifier, "hash");
  if (!ca) add_extension(cert.get(), signer, NID_authority_key_identifier, "keyid:always");
  if (X509_sign(cert.get(), issuer_key != nullptr ? issuer_key : key, EVP_sha256()) <= 0)
    fail("signing a certificate");
  return cert;
}

// The S/MIME (multipart/signed, text/plain) form the access control plugin reads: detached signature, the
// signer's certificate included.
std::string smime_sign(const std::string& text, X509* ca, EVP_PKEY* ca_key) {
  Ptr<BIO> in(check(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())), "BIO_new_mem_buf"));
  const int flags = PKCS7_DETACHED | PKCS7_TEXT | PKCS7_STREAM;
  Ptr<PKCS7> p7(check(PKCS7_sign(ca, ca_key, nullptr, in.get(), flags), "signing a document"));
  Ptr<BIO> out(check(BIO_new(BIO_s_mem()), "BIO_new"));
  check(SMIME_write_PKCS7(out.get(), p7.get(), in.get(), flags), "writing the S/MIME document");
  return read_bio(out.get());
}

std::string subject_of(X509* cert) {
  Ptr<BIO> bio(check(BIO_new(BIO_s_mem()), "BIO_new"));
  if (X509_NAME_print_ex(bio.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253) < 0) fail("subject");
  return read_bio(bio.get());
}

std::string xml_time(std::time_t t) {
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  return buf;
}

}  // namespace

InitReport init_security_dir(const InitOptions& o) {
  if (o.dir.empty()) throw std::invalid_argument("security init: no folder given");
  if (o.domains.min < 0 || o.domains.max < o.domains.min || o.domains.max > 232) {
    throw std::invalid_argument("security init: domain range must satisfy 0 <= min <= max <= 232");
  }
  if (o.valid_days < 1) throw std::invalid_argument("security init: validity must be at least one day");
  const fs::path root = fs::absolute(o.dir).lexically_normal();
  const fs::path ca_file = root / "ca.pem", ca_key_file = root / "ca_key.pem";
  InitReport report;
  if (o.force) {
    // Only what this tool makes: another file in the folder is left alone.
    for (const char* f : {"ca.pem", "ca_key.pem", "governance.xml", "governance.p7s"}) fs::remove(root / f);
    fs::remove_all(root / "identities");
  }
  Ptr<X509> ca;
  Ptr<EVP_PKEY> ca_key;
  if (fs::exists(ca_file) || fs::exists(ca_key_file)) {
    if (!fs::exists(ca_file) || !fs::exists(ca_key_file)) {
      throw std::runtime_error("security init: " + root.string() +
                               " has only one of ca.pem and ca_key.pem; use --force to start anew");
    }
    ca = load_cert(ca_file);
    ca_key = load_key(ca_key_file);
    if (X509_check_private_key(ca.get(), ca_key.get()) != 1) {
      throw std::runtime_error("security init: ca_key.pem is not the key of ca.pem in " + root.string());
    }
  } else {
    ca_key = new_key();
    ca = new_cert("ntvarm project CA", ca_key.get(), nullptr, nullptr, true, o.valid_days);
    write_file(ca_key_file, key_pem(ca_key.get()), true);
    write_file(ca_file, cert_pem(ca.get()), false);
    report.new_authority = true;
  }
  if (!fs::exists(root / "governance.p7s")) {
    const std::string governance = governance_xml(o.domains);
    write_file(root / "governance.xml", governance, false);
    write_file(root / "governance.p7s", smime_sign(governance, ca.get(), ca_key.get()), false);
  }
  const std::time_t now = std::time(nullptr);
  for (const Identity& id : o.identities) {
    const fs::path dir = root / "identities" / id.name;
    if (fs::exists(dir / "permissions.p7s") && fs::exists(dir / "cert.pem") && fs::exists(dir / "key.pem")) {
      report.kept.push_back(id.name);
      continue;
    }
    Ptr<EVP_PKEY> key = new_key();
    Ptr<X509> cert = new_cert(id.name, key.get(), ca.get(), ca_key.get(), false, o.valid_days);
    const std::string permissions =
        permissions_xml(id.name, subject_of(cert.get()), id.role, o.domains, xml_time(now - 86400),
                        xml_time(now + 86400L * o.valid_days));
    write_file(dir / "key.pem", key_pem(key.get()), true);
    write_file(dir / "cert.pem", cert_pem(cert.get()), false);
    write_file(dir / "permissions.xml", permissions, false);
    write_file(dir / "permissions.p7s", smime_sign(permissions, ca.get(), ca_key.get()), false);
    write_file(dir / "role", std::string(role_name(id.role)) + "\n", false);
    report.created.push_back(id.name);
  }
  return report;
}

std::string verify_signed_document(const std::string& signed_file, const std::string& ca_file) {
  const std::string text = read_file(signed_file);
  Ptr<X509> ca = load_cert(ca_file);
  Ptr<BIO> in(check(BIO_new_mem_buf(text.data(), static_cast<int>(text.size())), "BIO_new_mem_buf"));
  BIO* content_raw = nullptr;
  Ptr<PKCS7> p7(check(SMIME_read_PKCS7(in.get(), &content_raw), "reading S/MIME " + signed_file));
  Ptr<BIO> content(content_raw);
  Ptr<BIO> out(check(BIO_new(BIO_s_mem()), "BIO_new"));
  STACK_OF(X509)* signers = sk_X509_new_null();
  sk_X509_push(signers, ca.get());
  const int ok = PKCS7_verify(p7.get(), signers, nullptr, content.get(), out.get(),
                              PKCS7_TEXT | PKCS7_NOVERIFY | PKCS7_NOINTERN);
  sk_X509_free(signers);
  if (ok != 1) fail(signed_file + " is not signed by " + ca_file);
  return read_bio(out.get());
}

std::string certificate_subject(const std::string& cert_file) {
  Ptr<X509> cert = load_cert(cert_file);
  return subject_of(cert.get());
}

bool certificate_signed_by(const std::string& cert_file, const std::string& ca_file) {
  Ptr<X509> cert = load_cert(cert_file), ca = load_cert(ca_file);
  Ptr<X509_STORE> store(check(X509_STORE_new(), "X509_STORE_new"));
  check(X509_STORE_add_cert(store.get(), ca.get()), "X509_STORE_add_cert");
  Ptr<X509_STORE_CTX> ctx(check(X509_STORE_CTX_new(), "X509_STORE_CTX_new"));
  check(X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr), "X509_STORE_CTX_init");
  const bool ok = X509_verify_cert(ctx.get()) == 1;
  ERR_clear_error();
  return ok;
}

}  // namespace ntvarm::security
