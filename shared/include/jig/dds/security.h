#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace jig::dds {

/** One participant's DDS Security identity, from a directory made by `scripts/pki`:
 * `ca/identity_ca.pem`, `ca/identity_crl.pem`, `ca/permissions_ca.pem`,
 * `governance.p7s`, `identities/NAME.pem` and `.key`, `permissions/NAME.p7s`. */
struct SecurityIdentity {
  std::string dir;
  std::string name;  ///< the certificate's common name: an operator's name or a service's
  std::string role;  ///< observer, fixturer, supervisor or service (from the permissions)
  std::string identity_ca, crl, permissions_ca, governance, certificate, key, permissions;
  /** The largest datagram a handshake with any participant of `dir` may need (bytes):
   * its messages carry a certificate and signed permissions and are never fragmented;
   * Fast DDS fails (and aborts) with a smaller transport maxMessageSize. */
  std::uint32_t handshake_bytes = 0;
  /** The topics (patterns as in the permissions) this identity may write. */
  std::vector<std::string> writable_topics;

  /** Whether the permissions let this identity write `topic`. */
  bool MayWrite(const std::string& topic) const;
  /** "operator 'X' (observer) may not write fixtures" (a service: "service 'jig-world' may
   * not write ..."). */
  std::string WriteRefusal(const std::string& topic) const;
};

/** Loads and checks `name`'s identity in `dir`: every file is there, the certificate
 * was issued by the identity CA, is valid now and is not revoked, and the signed
 * permissions name this identity.
 * @throws std::invalid_argument naming the file and what is wrong with it, e.g.
 *         "certificate /pki/identities/bob.pem expired on 2021-01-01 00:00:00 UTC". */
SecurityIdentity LoadSecurityIdentity(const std::string& dir, const std::string& name);

/** Checks the certificate `file` against the CA certificate `ca` and, when `crl` is not
 * empty, the revocation list `crl`, at the current time.
 * @throws std::invalid_argument naming `file`: not readable, not issued by `ca`, not yet
 *         valid, expired or revoked. */
void CheckCertificate(const std::string& file, const std::string& ca, const std::string& crl);

/** The identity a participant named `participant_name` loads: the part after the last
 * ':' ("jig:alice" is "alice"), else the whole name ("jig-planner"). */
std::string IdentityOf(const std::string& participant_name);

/** What people call a topic: "jig/executor_commands" is "executor commands". */
std::string TopicWhat(const std::string& topic);

}  // namespace jig::dds
