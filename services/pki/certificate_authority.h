// A sweep's certificate authority over OpenSSL's C API (no `openssl` processes): an EC P-256 key
// and self-signed certificate that issue identity certificates, sign the governance and
// permissions documents as S/MIME (what `openssl smime -sign -text` writes and Fast DDS's
// Access-Permissions plugin verifies), and sign certificate revocation lists. Also the checks a
// participant's files get before Fast DDS sees them (chain, validity, revocation, signatures), so
// that a bad file is reported by name instead of as a silent failure to discover.
//
// Files are PEM. Keys are written unencrypted with mode 0600: the directory is the secret.
//
// Thread safety: a CertificateAuthority is used from one thread; the free functions are
// reentrant.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/common/status.h"

namespace btrl::pki {

// An identity certificate's facts, as read back from its PEM file.
struct CertificateInfo {
  std::string subject;  // RFC 2253, e.g. "CN=w1,O=btrl"
  std::string serial_hex;
  int64_t not_before = 0;  // seconds since the epoch
  int64_t not_after = 0;
};

struct IssuedIdentity {
  std::string key_pem;   // the participant's private key
  std::string cert_pem;  // its certificate, signed by the CA
  CertificateInfo info;
};

class CertificateAuthority {
 public:
  // A new CA: an EC prime256v1 key and a self-signed certificate valid for `days` (CA:TRUE).
  static StatusOr<std::unique_ptr<CertificateAuthority>> Create(const std::string& common_name, int days);
  // The CA of `key_file` and `cert_file` (PEM); errors name the file and what was wrong with it.
  static StatusOr<std::unique_ptr<CertificateAuthority>> Load(const std::string& key_file,
                                                              const std::string& cert_file);
  ~CertificateAuthority();
  CertificateAuthority(const CertificateAuthority&) = delete;
  CertificateAuthority& operator=(const CertificateAuthority&) = delete;

  std::string KeyPem() const;
  std::string CertPem() const;

  // A new EC P-256 key and a certificate for subject "CN=<common_name>,O=btrl", valid from
  // `not_before` for `days` days (days 0: it expires at not_before; for tests of expiry).
  StatusOr<IssuedIdentity> Issue(const std::string& common_name, int64_t not_before, int days);

  // `text` signed as detached S/MIME with the text/plain header (PKCS7_TEXT | PKCS7_DETACHED).
  StatusOr<std::string> SignSmime(const std::string& text);

  // A CRL (PEM) listing `revoked_serials_hex`, valid from now for `days`.
  StatusOr<std::string> MakeCrl(const std::vector<std::string>& revoked_serials_hex, int days);

  struct Impl;

 private:
  explicit CertificateAuthority(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// The facts of the certificate in `cert_file`.
StatusOr<CertificateInfo> ReadCertificate(const std::string& cert_file);

// OK if `cert_file` is signed by the CA in `ca_file`, valid now, not listed in `crl_file` (if
// non-empty) and matches the private key in `key_file` (if non-empty). The error names the file
// and the reason ("expired on ...", "revoked", "not issued by ...").
Status VerifyIdentity(const std::string& ca_file, const std::string& crl_file, const std::string& cert_file,
                      const std::string& key_file);

// The content of the S/MIME document `signed_file` after checking its signature against the CA
// in `ca_file`; the error names the file.
StatusOr<std::string> VerifySmimeFile(const std::string& ca_file, const std::string& signed_file);

// Writes `content` to `path` atomically (a temporary file renamed over it) with `mode`.
Status WriteFileAtomically(const std::string& path, const std::string& content, unsigned mode);

}  // namespace btrl::pki
