#include <fmt/format.h>
#include <fnmatch.h>
#include <jig/dds/security.h>
#include <openssl/bio.h>
#include <openssl/pem.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>
#include <tinyxml2.h>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

namespace jig::dds {
namespace {

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};
struct X509Free {
  void operator()(X509* x) const { X509_free(x); }
};
struct CrlFree {
  void operator()(X509_CRL* x) const { X509_CRL_free(x); }
};
using X509Ptr = std::unique_ptr<X509, X509Free>;
using CrlPtr = std::unique_ptr<X509_CRL, CrlFree>;

std::unique_ptr<std::FILE, FileCloser> OpenFile(const std::string& file, const std::string& what) {
  std::unique_ptr<std::FILE, FileCloser> f(std::fopen(file.c_str(), "r"));
  if (!f) throw std::invalid_argument(fmt::format("{} {} cannot be read", what, file));
  return f;
}

X509Ptr ReadCertificate(const std::string& file, const std::string& what) {
  auto f = OpenFile(file, what);
  X509Ptr cert(PEM_read_X509(f.get(), nullptr, nullptr, nullptr));
  if (!cert) throw std::invalid_argument(fmt::format("{} {} is not a PEM certificate", what, file));
  return cert;
}

// The subject as DDS Security permissions name it (RFC 2253: the last component first).
std::string SubjectText(X509* cert) {
  std::unique_ptr<BIO, decltype(&BIO_free)> out(BIO_new(BIO_s_mem()), &BIO_free);
  X509_NAME_print_ex(out.get(), X509_get_subject_name(cert), 0, XN_FLAG_RFC2253);
  char* data = nullptr;
  const long size = BIO_get_mem_data(out.get(), &data);
  return std::string(data, static_cast<std::size_t>(size));
}

std::string TimeText(const ASN1_TIME* time) {
  std::tm tm{};
  if (ASN1_TIME_to_tm(time, &tm) != 1) return "an unreadable time";
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return text;
}

void RequireFile(const std::string& file, const std::string& what) {
  if (!std::ifstream(file)) {
    throw std::invalid_argument(fmt::format("{} {} cannot be read", what, file));
  }
}

// The signed document inside an S/MIME file made with `openssl smime -sign -text`:
// the XML is the clear part of the multipart message.
std::string SignedXml(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw std::invalid_argument(fmt::format("permissions {} cannot be read", file));
  std::stringstream text;
  text << in.rdbuf();
  const std::string all = text.str();
  const auto begin = all.find("<?xml");
  const auto end = all.find("</dds>");
  if (begin == std::string::npos || end == std::string::npos || end < begin) {
    throw std::invalid_argument(
        fmt::format("permissions {} holds no signed permissions document", file));
  }
  return all.substr(begin, end + 6 - begin);
}

// The largest file of `dir` with extension `ext`, in bytes (0 without one).
std::uintmax_t LargestFile(const std::string& dir, const std::string& ext) {
  std::uintmax_t largest = 0;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(dir, error)) {
    if (entry.path().extension() == ext) largest = std::max(largest, entry.file_size(error));
  }
  return largest;
}

// A handshake message beyond its certificate and permissions (measured: 5300-byte
// datagrams fail and 5400 pass between a fixturer and a supervisor of scripts/pki,
// whose certificate and permissions are 3599 bytes together), with some room.
constexpr std::uintmax_t kHandshakeOverhead = 2048;

}  // namespace

void CheckCertificate(const std::string& file, const std::string& ca, const std::string& crl) {
  X509Ptr cert = ReadCertificate(file, "certificate");
  X509Ptr authority = ReadCertificate(ca, "CA certificate");
  EVP_PKEY* ca_key = X509_get0_pubkey(authority.get());
  if (X509_check_issued(authority.get(), cert.get()) != X509_V_OK || ca_key == nullptr ||
      X509_verify(cert.get(), ca_key) != 1) {
    throw std::invalid_argument(fmt::format("certificate {} was not issued by {}", file, ca));
  }
  const std::time_t now = std::time(nullptr);
  if (X509_cmp_time(X509_get0_notBefore(cert.get()), const_cast<std::time_t*>(&now)) > 0) {
    throw std::invalid_argument(fmt::format("certificate {} is not valid before {}", file,
                                            TimeText(X509_get0_notBefore(cert.get()))));
  }
  if (X509_cmp_time(X509_get0_notAfter(cert.get()), const_cast<std::time_t*>(&now)) < 0) {
    throw std::invalid_argument(fmt::format("certificate {} expired on {}", file,
                                            TimeText(X509_get0_notAfter(cert.get()))));
  }
  if (crl.empty()) return;
  auto f = OpenFile(crl, "revocation list");
  CrlPtr list(PEM_read_X509_CRL(f.get(), nullptr, nullptr, nullptr));
  if (!list) throw std::invalid_argument(fmt::format("revocation list {} is not a PEM CRL", crl));
  if (X509_CRL_verify(list.get(), ca_key) != 1) {
    throw std::invalid_argument(fmt::format("revocation list {} was not signed by {}", crl, ca));
  }
  X509_REVOKED* revoked = nullptr;
  if (X509_CRL_get0_by_cert(list.get(), &revoked, cert.get()) == 1) {
    throw std::invalid_argument(fmt::format("certificate {} was revoked on {} ({})", file,
                                            TimeText(X509_REVOKED_get0_revocationDate(revoked)),
                                            crl));
  }
}

std::string IdentityOf(const std::string& participant_name) {
  const auto colon = participant_name.rfind(':');
  return colon == std::string::npos ? participant_name : participant_name.substr(colon + 1);
}

std::string TopicWhat(const std::string& topic) {
  std::string what = topic.rfind("jig/", 0) == 0 ? topic.substr(4) : topic;
  std::replace(what.begin(), what.end(), '_', ' ');
  return what;
}

bool SecurityIdentity::MayWrite(const std::string& topic) const {
  return std::any_of(writable_topics.begin(), writable_topics.end(), [&](const std::string& p) {
    return fnmatch(p.c_str(), topic.c_str(), 0) == 0;
  });
}

std::string SecurityIdentity::WriteRefusal(const std::string& topic) const {
  if (role == "service") {
    return fmt::format("service '{}' may not write {}", name, TopicWhat(topic));
  }
  return fmt::format("operator '{}' ({}) may not write {}", name, role, TopicWhat(topic));
}

SecurityIdentity LoadSecurityIdentity(const std::string& dir, const std::string& name) {
  SecurityIdentity id;
  id.dir = dir;
  id.name = name;
  id.identity_ca = dir + "/ca/identity_ca.pem";
  id.crl = dir + "/ca/identity_crl.pem";
  id.permissions_ca = dir + "/ca/permissions_ca.pem";
  id.governance = dir + "/governance.p7s";
  id.certificate = dir + "/identities/" + name + ".pem";
  id.key = dir + "/identities/" + name + ".key";
  id.permissions = dir + "/permissions/" + name + ".p7s";
  RequireFile(id.identity_ca, "identity CA");
  RequireFile(id.permissions_ca, "permissions CA");
  RequireFile(id.governance, "governance");
  if (!std::ifstream(id.certificate)) {
    throw std::invalid_argument(
        fmt::format("no identity for '{}' in {} ({} cannot be read)", name, dir, id.certificate));
  }
  RequireFile(id.key, "private key");
  if (!std::ifstream(id.crl)) id.crl.clear();
  CheckCertificate(id.certificate, id.identity_ca, id.crl);

  const std::uintmax_t needed = LargestFile(dir + "/permissions", ".p7s") +
                                LargestFile(dir + "/identities", ".pem") + kHandshakeOverhead;
  id.handshake_bytes = static_cast<std::uint32_t>((needed + 1023) / 1024 * 1024);

  tinyxml2::XMLDocument doc;
  const std::string xml = SignedXml(id.permissions);
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS) {
    throw std::invalid_argument(
        fmt::format("permissions {} are not XML: {}", id.permissions, doc.ErrorStr()));
  }
  const tinyxml2::XMLElement* grant = nullptr;
  if (const auto* dds = doc.FirstChildElement("dds")) {
    if (const auto* permissions = dds->FirstChildElement("permissions")) {
      grant = permissions->FirstChildElement("grant");
    }
  }
  const char* grant_name = grant ? grant->Attribute("name") : nullptr;
  const std::string expected = fmt::format(":{}", name);
  const std::string granted = grant_name ? grant_name : "";
  if (granted.size() <= expected.size() ||
      granted.compare(granted.size() - expected.size(), expected.size(), expected) != 0) {
    throw std::invalid_argument(
        fmt::format("permissions {} grant nothing to '{}'", id.permissions, name));
  }
  id.role = granted.substr(0, granted.size() - expected.size());
  // Fast DDS refuses a subject that differs without a word: say which.
  const auto* subject = grant->FirstChildElement("subject_name");
  const std::string granted_subject = subject && subject->GetText() ? subject->GetText() : "";
  const std::string certified = SubjectText(ReadCertificate(id.certificate, "certificate").get());
  if (granted_subject != certified) {
    throw std::invalid_argument(fmt::format("permissions {} grant '{}', but certificate {} is '{}'",
                                            id.permissions, granted_subject, id.certificate,
                                            certified));
  }
  for (const auto* rule = grant->FirstChildElement("allow_rule"); rule;
       rule = rule->NextSiblingElement("allow_rule")) {
    for (const auto* publish = rule->FirstChildElement("publish"); publish;
         publish = publish->NextSiblingElement("publish")) {
      const auto* topics = publish->FirstChildElement("topics");
      for (const auto* t = topics ? topics->FirstChildElement("topic") : nullptr; t;
           t = t->NextSiblingElement("topic")) {
        if (t->GetText()) id.writable_topics.emplace_back(t->GetText());
      }
    }
  }
  return id;
}

}  // namespace jig::dds
