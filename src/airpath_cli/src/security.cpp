// Copyright 2026 airpath developers. Apache-2.0.
// Checks a DDS Security folder with OpenSSL (the library Cyclone's builtin plugins use) so that a
// bad file is reported in one line that names it. Cyclone 0.10.2 itself only logs, for example,
// "Subject name is invalid" for permissions made for another identity, or a PKCS7 digest failure
// without the file's name for a tampered governance document, and then fails the participant.
#include "airpath_cli/security.hpp"

#include <openssl/asn1.h>
#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/objects.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <tinyxml2.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <memory>
#include <set>
#include <utility>
#include <vector>

#include "airpath_cli/deploy.hpp"

namespace airpath::cli {
namespace {

template <class T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const noexcept { Free(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using Cert = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
void free_cert_stack(STACK_OF(X509) * s) { sk_X509_free(s); }  // the certificates stay owned
using Certs = std::unique_ptr<STACK_OF(X509), Deleter<STACK_OF(X509), free_cert_stack>>;

/// How to fix a problem with the files of identity 'name' in 'dir'.
std::string remake(const std::string& dir, const std::string& name) {
  return "tools/make_certs " + dir + (name.empty() ? "" : " " + name);
}

/// OpenSSL's reason for the last failure (and clears its queue), or "".
std::string openssl_reason() {
  const unsigned long code = ERR_peek_last_error();
  ERR_clear_error();
  const char* reason = code != 0 ? ERR_reason_error_string(code) : nullptr;
  return reason != nullptr ? std::string(" (") + reason + ")" : std::string();
}

Bio open_file(const std::string& path, const std::string& fix) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw DeployError(path, 0, "missing; create it with " + fix);
  }
  Bio bio(BIO_new_file(path.c_str(), "r"));
  if (!bio) {
    ERR_clear_error();
    throw DeployError(path, 0, "cannot be read (permissions of the file?)");
  }
  return bio;
}

Cert read_cert(const std::string& path, const std::string& fix) {
  const Bio bio = open_file(path, fix);
  Cert cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr));
  if (!cert) {
    throw DeployError(path, 0, "not a PEM certificate" + openssl_reason() + "; create it with " + fix);
  }
  return cert;
}

std::string utc_text(const ASN1_TIME* t) {
  std::tm tm{};
  if (ASN1_TIME_to_tm(t, &tm) != 1) {
    return "?";
  }
  char text[32];
  std::strftime(text, sizeof(text), "%Y-%m-%d %H:%M:%S UTC", &tm);
  return text;
}

std::string utc_text(int64_t s) {
  const std::time_t t = static_cast<std::time_t>(s);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char text[32];
  std::strftime(text, sizeof(text), "%Y-%m-%d %H:%M:%S UTC", &tm);
  return text;
}

void check_validity(const X509* cert, const std::string& path, int64_t now_s,
                    const std::string& fix) {
  const auto now = static_cast<std::time_t>(now_s);
  if (ASN1_TIME_cmp_time_t(X509_get0_notBefore(cert), now) > 0) {
    throw DeployError(path, 0, "certificate not valid before " +
                                 utc_text(X509_get0_notBefore(cert)) +
                                 " (is this machine's clock right?)");
  }
  if (ASN1_TIME_cmp_time_t(X509_get0_notAfter(cert), now) < 0) {
    throw DeployError(path, 0, "certificate expired on " + utc_text(X509_get0_notAfter(cert)) +
                                 "; renew it with " + fix);
  }
}

std::string trim(std::string s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  const auto last = s.find_last_not_of(" \t\r\n");
  return first == std::string::npos ? std::string() : s.substr(first, last - first + 1);
}

/// The attribute=value tokens of the identity certificate's subject ("CN=robot", "O=airpath").
std::vector<std::string> subject_of(const X509* cert) {
  std::vector<std::string> tokens;
  const X509_NAME* name = X509_get_subject_name(cert);
  for (int i = 0; i < X509_NAME_entry_count(name); ++i) {
    const X509_NAME_ENTRY* entry = X509_NAME_get_entry(name, i);
    const char* key = OBJ_nid2sn(OBJ_obj2nid(X509_NAME_ENTRY_get_object(entry)));
    const ASN1_STRING* data = X509_NAME_ENTRY_get_data(entry);
    tokens.push_back(std::string(key != nullptr ? key : "?") + "=" +
                     std::string(reinterpret_cast<const char*>(ASN1_STRING_get0_data(data)),
                                 static_cast<size_t>(ASN1_STRING_length(data))));
  }
  return tokens;
}

/// Whether a grant's subject_name names the identity, as Cyclone 0.10.2's access control does
/// (measured): the text is split at ',', '/' and '|' without trimming, attribute names are case
/// sensitive, and every attribute=value of the certificate must be among the tokens.
bool grant_names(const std::string& grant, const std::vector<std::string>& identity) {
  std::set<std::string> tokens;
  size_t start = 0;
  while (start <= grant.size()) {
    const size_t end = std::min(grant.find_first_of(",/|", start), grant.size());
    tokens.insert(grant.substr(start, end - start));
    start = end + 1;
  }
  for (const auto& t : identity) {
    if (tokens.count(t) == 0) {
      return false;
    }
  }
  return !identity.empty();
}

std::string subject_text(const std::vector<std::string>& identity) {
  std::string out;
  for (const auto& t : identity) {
    out += (out.empty() ? "" : ",") + t;
  }
  return out;
}

/// Verifies the S/MIME signature of 'path' against 'ca' and returns the signed text.
std::string signed_content(const std::string& path, X509* ca, const std::string& ca_path,
                           const std::string& fix) {
  const Bio bio = open_file(path, fix);
  BIO* raw_content = nullptr;
  const Pkcs7 p7(SMIME_read_PKCS7(bio.get(), &raw_content));
  const Bio content(raw_content);
  if (!p7) {
    throw DeployError(path, 0, "not an S/MIME signed document" + openssl_reason() +
                                 "; sign it again with " + fix);
  }
  const Store store(X509_STORE_new());
  const Bio out(BIO_new(BIO_s_mem()));
  const Certs signers(sk_X509_new_null());
  if (!store || !out || !signers || X509_STORE_add_cert(store.get(), ca) != 1 ||
      sk_X509_push(signers.get(), ca) <= 0) {
    throw DeployError(path, 0, "cannot check its signature: out of memory" + openssl_reason());
  }
  // PKCS7_TEXT: the signed part starts with a text/plain MIME header (openssl smime -text),
  // as Cyclone's access control plugin reads it. PKCS7_NOINTERN: the signer must be the CA
  // itself, not a certificate the document brings along (which Cyclone 0.10.2 would accept
  // if it chains to the CA: tools/make_certs keeps identities under another CA for that).
  if (PKCS7_verify(p7.get(), signers.get(), store.get(), content.get(), out.get(),
                   PKCS7_TEXT | PKCS7_NOINTERN) != 1) {
    throw DeployError(path, 0, "the signature does not verify against " + ca_path +
                                 openssl_reason() +
                                 ": changed after signing, or signed by another CA; sign it "
                                 "again with " + fix);
  }
  char* data = nullptr;
  const long size = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<size_t>(size));
}

/// A permissions xs:dateTime in s since the Unix epoch, as strictly as Cyclone reads it:
/// YYYY-MM-DDTHH:MM:SS, then nothing (UTC), Z, or an offset +HH:MM / -HH:MM.
bool parse_date_time(const char* text, int64_t& out) {
  if (text == nullptr) {
    return false;
  }
  const std::string t = trim(text);
  const auto digits = [&](size_t at, size_t n, int& value) {
    value = 0;
    for (size_t i = at; i < at + n; ++i) {
      if (i >= t.size() || !std::isdigit(static_cast<unsigned char>(t[i]))) {
        return false;
      }
      value = value * 10 + (t[i] - '0');
    }
    return true;
  };
  int year = 0, month = 0, day = 0, hour = 0, minute = 0, second = 0;
  if (t.size() < 19 || !digits(0, 4, year) || t[4] != '-' || !digits(5, 2, month) ||
      t[7] != '-' || !digits(8, 2, day) || t[10] != 'T' || !digits(11, 2, hour) ||
      t[13] != ':' || !digits(14, 2, minute) || t[16] != ':' || !digits(17, 2, second)) {
    return false;
  }
  int offset_s = 0;
  const std::string zone = t.substr(19);
  if (zone == "Z" || zone.empty()) {
    offset_s = 0;
  } else if (zone.size() == 6 && (zone[0] == '+' || zone[0] == '-') && zone[3] == ':') {
    int oh = 0, om = 0;
    if (!digits(20, 2, oh) || !digits(23, 2, om) || oh > 14 || om > 59) {
      return false;
    }
    offset_s = (zone[0] == '+' ? 1 : -1) * (oh * 3600 + om * 60);
  } else {
    return false;
  }
  static constexpr int kDays[] = {31, 28, 31, 30, 31, 30, 31, 31, 30, 31, 30, 31};
  const bool leap = (year % 4 == 0 && year % 100 != 0) || year % 400 == 0;
  if (year < 1970 || year > 2262 || month < 1 || month > 12 || day < 1 ||
      day > kDays[month - 1] + (month == 2 && leap ? 1 : 0) || hour > 23 || minute > 59 ||
      second > 59) {
    return false;
  }
  std::tm tm{};
  tm.tm_year = year - 1900;
  tm.tm_mon = month - 1;
  tm.tm_mday = day;
  tm.tm_hour = hour;
  tm.tm_min = minute;
  tm.tm_sec = second;
  out = static_cast<int64_t>(timegm(&tm)) - offset_s;
  return true;
}

const char* child_text(const tinyxml2::XMLElement* e, const char* name) {
  const auto* child = e != nullptr ? e->FirstChildElement(name) : nullptr;
  return child != nullptr ? child->GetText() : nullptr;
}

void check_permissions(const std::string& xml, const std::string& path,
                       const std::vector<std::string>& identity,
                       const std::string& identity_path, int64_t now_s, const std::string& fix) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS) {
    throw DeployError(path, 0, std::string("the signed document is not XML: ") + doc.ErrorStr());
  }
  const auto* root = doc.RootElement();
  const auto* permissions = root != nullptr ? root->FirstChildElement("permissions") : nullptr;
  if (permissions == nullptr) {
    throw DeployError(path, 0, "no <dds><permissions> in the signed document; not a DDS "
                               "Security permissions document");
  }
  std::string granted;
  for (const auto* grant = permissions->FirstChildElement("grant"); grant != nullptr;
       grant = grant->NextSiblingElement("grant")) {
    const char* subject = child_text(grant, "subject_name");
    const std::string text = subject != nullptr ? trim(subject) : std::string();
    if (!grant_names(text, identity)) {
      granted += (granted.empty() ? "'" : ", '") + text + "'";
      continue;
    }
    const auto* validity = grant->FirstChildElement("validity");
    int64_t not_before = 0;
    int64_t not_after = 0;
    if (!parse_date_time(child_text(validity, "not_before"), not_before) ||
        !parse_date_time(child_text(validity, "not_after"), not_after)) {
      throw DeployError(path, 0, "the grant for '" + text + "' has no valid <validity> "
                                 "(not_before, not_after as YYYY-MM-DDTHH:MM:SS[Z|+HH:MM])");
    }
    // Cyclone: valid strictly between the two.
    if (now_s <= not_before) {
      throw DeployError(path, 0, "the grant for '" + text + "' is not valid before " +
                                   utc_text(not_before) + " (is this machine's clock right?)");
    }
    if (now_s >= not_after) {
      throw DeployError(path, 0, "the grant for '" + text + "' expired on " +
                                   utc_text(not_after) + "; renew it with " + fix);
    }
    return;
  }
  throw DeployError(path, 0, "grants " + (granted.empty() ? std::string("no subject") : granted) +
                               ", not this identity '" + subject_text(identity) + "' of " +
                               identity_path + ": permissions for another identity? Use the "
                               "ones made with it (" + fix + ")");
}

}  // namespace

core::SecurityFiles security_files(const std::string& dir, const std::string& name) {
  const std::filesystem::path d(dir);
  const std::filesystem::path own = d / name;
  core::SecurityFiles f;
  f.identity_ca = (d / "identity_ca.pem").string();
  f.permissions_ca = (d / "permissions_ca.pem").string();
  f.governance = (d / "governance.p7s").string();
  f.identity_certificate = (own / "identity.pem").string();
  f.private_key = (own / "key.pem").string();
  f.permissions = (own / "permissions.p7s").string();
  return f;
}

void check_security_files(const core::SecurityFiles& files, const std::string& dir,
                          const std::string& name, int64_t now_s) {
  const std::string fix_all = remake(dir, "");
  const std::string fix = remake(dir, name);
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    throw DeployError(dir, 0, "no such folder; create the DDS Security files with " + fix_all);
  }
  const Cert identity_ca = read_cert(files.identity_ca, fix_all);
  check_validity(identity_ca.get(), files.identity_ca, now_s, fix_all);
  const Cert permissions_ca = read_cert(files.permissions_ca, fix_all);
  check_validity(permissions_ca.get(), files.permissions_ca, now_s, fix_all);

  const Cert identity = read_cert(files.identity_certificate, fix);
  if (X509_verify(identity.get(), X509_get0_pubkey(identity_ca.get())) != 1) {
    ERR_clear_error();
    throw DeployError(files.identity_certificate, 0,
                      "not signed by the CA " + files.identity_ca + "; make it with " + fix);
  }
  check_validity(identity.get(), files.identity_certificate, now_s, fix);
  {
    const Bio bio = open_file(files.private_key, fix);
    // No passphrase: without this callback OpenSSL would prompt on the terminal and wait.
    const auto no_passphrase = [](char*, int, int, void*) { return 0; };
    const Key key(PEM_read_bio_PrivateKey(bio.get(), nullptr, no_passphrase, nullptr));
    if (!key) {
      throw DeployError(files.private_key, 0, "not a PEM private key without passphrase" +
                                                openssl_reason() + "; make it with " + fix);
    }
    if (X509_check_private_key(identity.get(), key.get()) != 1) {
      ERR_clear_error();
      throw DeployError(files.private_key, 0, "not the key of " + files.identity_certificate +
                                                "; make both with " + fix);
    }
  }

  const std::string governance =
    signed_content(files.governance, permissions_ca.get(), files.permissions_ca, fix_all);
  {
    tinyxml2::XMLDocument doc;
    const auto* root = doc.Parse(governance.c_str(), governance.size()) == tinyxml2::XML_SUCCESS
                         ? doc.RootElement()
                         : nullptr;
    if (root == nullptr || root->FirstChildElement("domain_access_rules") == nullptr) {
      throw DeployError(files.governance, 0, "the signed document is not a DDS Security "
                                             "governance document (no <dds><domain_access_rules>)");
    }
  }
  const std::string permissions =
    signed_content(files.permissions, permissions_ca.get(), files.permissions_ca, fix);
  check_permissions(permissions, files.permissions, subject_of(identity.get()),
                    files.identity_certificate, now_s, fix);
}

}  // namespace airpath::cli
