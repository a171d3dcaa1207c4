// Where a sweep's PKI directory (`btrl pki init DIR`) keeps each file. Shared by the tool that
// writes them (pki_directory.h) and the DDS adapter that points Fast DDS at them
// (services/common/dds_security.h). Header-only; no OpenSSL.
//
//   DIR/ca.key.pem                       the CA's private key (0600; only `btrl pki` needs it)
//   DIR/ca.cert.pem                      identity CA and permissions CA (one CA signs both)
//   DIR/governance.xml, governance.p7s   the domain governance, plain and S/MIME-signed
//   DIR/crl.pem                          the CA's certificate revocation list (`btrl pki revoke`)
//   DIR/issued.tsv                       serial, name, role, not_after, valid|revoked per identity
//   DIR/identities/NAME/key.pem          NAME's private key (0600)
//   DIR/identities/NAME/cert.pem         NAME's identity certificate
//   DIR/identities/NAME/permissions.xml, permissions.p7s   NAME's permissions, plain and signed
//
// A host needs everything except ca.key.pem and the other identities' key.pem.
#pragma once

#include <string>

namespace btrl::pki::layout {

inline std::string CaKey(const std::string& dir) { return dir + "/ca.key.pem"; }
inline std::string CaCert(const std::string& dir) { return dir + "/ca.cert.pem"; }
inline std::string Governance(const std::string& dir) { return dir + "/governance.xml"; }
inline std::string GovernanceSigned(const std::string& dir) { return dir + "/governance.p7s"; }
inline std::string Crl(const std::string& dir) { return dir + "/crl.pem"; }
inline std::string Registry(const std::string& dir) { return dir + "/issued.tsv"; }
inline std::string IdentityDir(const std::string& dir, const std::string& name) {
  return dir + "/identities/" + name;
}
inline std::string Key(const std::string& dir, const std::string& name) { return IdentityDir(dir, name) + "/key.pem"; }
inline std::string Cert(const std::string& dir, const std::string& name) { return IdentityDir(dir, name) + "/cert.pem"; }
inline std::string Permissions(const std::string& dir, const std::string& name) {
  return IdentityDir(dir, name) + "/permissions.xml";
}
inline std::string PermissionsSigned(const std::string& dir, const std::string& name) {
  return IdentityDir(dir, name) + "/permissions.p7s";
}

}  // namespace btrl::pki::layout
