// The DDS-Security 1.1 access-control documents of a btrl sweep, as XML text (before signing):
// the domain governance (what is protected, for every participant) and one participant's
// permissions (what its identity may publish and subscribe). Schemas: OMG DDS-Security 1.1,
// omg_shared_ca_governance.xsd and omg_shared_ca_permissions.xsd, as Fast DDS 2.9 parses them.
//
// Thread safety: pure functions.
#pragma once

#include <cstdint>
#include <string>

#include "services/pki/roles.h"

namespace btrl::pki {

// The topics a sweep protects (Fast DDS matches topic expressions with fnmatch).
inline constexpr const char* kProtectedTopics = "rt/btrl/*";

struct GovernanceOptions {
  int domain_min = 0;    // the rule covers these DDS domains
  int domain_max = 232;  // (Fast DDS's highest valid UDP domain id)
};

// Governance: authentication required, unauthenticated participants not allowed, join access
// control on; discovery and liveliness encrypted; on rt/btrl/* read and write access control
// with discovery, liveliness, metadata (submessages) and data (payload) encrypted with AES-GCM.
std::string GovernanceXml(const GovernanceOptions& options);

struct PermissionsOptions {
  std::string subject_name;  // RFC 2253 subject of the identity certificate, e.g. "CN=w1,O=btrl"
  std::string grant_name;    // a label for the grant
  int64_t not_before = 0;    // validity, seconds since the epoch (UTC): the certificate's
  int64_t not_after = 0;
  int domain_min = 0;
  int domain_max = 232;
  Role role = Role::kReader;
};

// Permissions: one grant for `subject_name` that allows exactly GrantsFor(role) on the domains,
// default DENY.
std::string PermissionsXml(const PermissionsOptions& options);

// "2026-01-27T13:00:00" (UTC), the xs:dateTime form the documents use.
std::string XmlDateTime(int64_t unix_seconds);

}  // namespace btrl::pki
