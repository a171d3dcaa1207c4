// DDS-Security for one btrl participant: the Fast DDS 2.9 properties that turn on the builtin
// plugins — authentication (builtin.PKI-DH), access control (builtin.Access-Permissions) and
// cryptography (builtin.AES-GCM-GMAC) — for identity NAME of a PKI directory made by
// `btrl pki init` / `btrl pki issue` (layout: services/pki/pki_layout.h).
//
// Before Fast DDS sees them, every file is checked: it exists (the error names the missing file),
// the certificate chains to the directory's CA, is valid now and not revoked, the private key
// matches, and the governance and permissions carry the CA's signature. Fast DDS itself only logs
// such failures and then silently discovers no one.
//
// Thread safety: pure functions over files; reentrant.
#pragma once

#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastrtps/rtps/attributes/PropertyPolicy.h>

#include <string>

#include "core/common/status.h"

namespace btrl::dds {

// The environment variable that names the PKI directory (with security off when unset).
inline constexpr const char* kSecurityDirEnv = "BTRL_DDS_SECURITY";
// The environment variable that names this process's identity in that directory.
inline constexpr const char* kSecurityIdentityEnv = "BTRL_DDS_IDENTITY";

// The files Fast DDS is pointed at for one identity (absolute paths).
struct SecurityFiles {
  std::string identity_ca;     // DIR/ca.cert.pem
  std::string identity_crl;    // DIR/crl.pem
  std::string certificate;     // DIR/identities/NAME/cert.pem
  std::string private_key;     // DIR/identities/NAME/key.pem
  std::string permissions_ca;  // DIR/ca.cert.pem
  std::string governance;      // DIR/governance.p7s
  std::string permissions;     // DIR/identities/NAME/permissions.p7s
};

// The paths for `name` in `dir` (made absolute; nothing is read).
SecurityFiles LocateSecurityFiles(const std::string& dir, const std::string& name);

// NotFound naming the first missing or unreadable file (and the `btrl pki` command that makes it).
Status CheckSecurityFilesExist(const SecurityFiles& files);

// CheckSecurityFilesExist, then the certificate (chain, validity, CRL, key) and the signatures of
// the governance and permissions; errors name the file and the reason.
Status VerifySecurityFiles(const SecurityFiles& files);

// The properties for `files` (no checks): dds.sec.auth.plugin = builtin.PKI-DH with
// identity_ca / identity_certificate / identity_crl / private_key, dds.sec.access.plugin =
// builtin.Access-Permissions with permissions_ca / governance / permissions, dds.sec.crypto.plugin =
// builtin.AES-GCM-GMAC. `with_crl` false leaves out identity_crl (tests of a peer that ignores it).
eprosima::fastrtps::rtps::PropertyPolicy SecurityProperties(const SecurityFiles& files, bool with_crl = true);

// VerifySecurityFiles(LocateSecurityFiles(dir, name)), then adds SecurityProperties to `qos`.
Status EnableSecurity(const std::string& dir, const std::string& name,
                      eprosima::fastdds::dds::DomainParticipantQos* qos);

}  // namespace btrl::dds
