// A sweep's PKI directory (layout in pki_layout.h): the operations behind `btrl pki init`,
// `issue` and `revoke`. Each operation validates its input first and writes files atomically, so a
// refused command leaves the directory as it was.
//
// Revocation: the CA's CRL (DIR/crl.pem) lists every revoked serial; participants load it at
// creation through dds.sec.auth.builtin.PKI-DH.identity_crl, and Fast DDS 2.9 then refuses the
// revoked certificate in the authentication handshake. A participant that is already running keeps
// the CRL it loaded: restart the sweep's processes (or the revoked host's peers) after a revoke.
//
// Thread safety: none; one `btrl pki` process at a time per directory.
#pragma once

#include <string>
#include <vector>

#include "core/common/status.h"
#include "services/pki/roles.h"

namespace btrl::pki {

struct InitOptions {
  int ca_days = 3650;  // the CA certificate's validity; the documents cover DDS domains 0..232
};

struct IssueOptions {
  Role role = Role::kReader;
  // Validity in days from now minus 5 minutes (clock skew between hosts). 0 gives a certificate
  // that has already expired, for testing that it is refused.
  int days = 365;
};

struct IssuedEntry {
  std::string serial_hex;
  std::string name;
  std::string role;
  int64_t not_after = 0;
  bool revoked = false;
};

// Creates DIR (mode 0700) with a new CA, the signed governance and an empty CRL. Fails with
// AlreadyExists if DIR already holds a CA.
Status InitPki(const std::string& dir, const InitOptions& options);

// Issues NAME's key, certificate and signed permissions for `options.role`. NAME is 1-64 of
// [A-Za-z0-9._-] starting with a letter or digit. Fails with AlreadyExists if NAME holds a valid
// (unrevoked) certificate: revoke it first.
StatusOr<IssuedEntry> IssueIdentity(const std::string& dir, const std::string& name, const IssueOptions& options);

// Revokes NAME's current certificate: marks it in the registry and re-signs DIR/crl.pem with it.
StatusOr<IssuedEntry> RevokeIdentity(const std::string& dir, const std::string& name);

// The registry, in issue order.
StatusOr<std::vector<IssuedEntry>> ListIdentities(const std::string& dir);

// InvalidArgument naming the rule if `name` is not a valid identity name.
Status ValidateIdentityName(const std::string& name);

}  // namespace btrl::pki
