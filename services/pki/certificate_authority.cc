#include "services/pki/certificate_authority.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <openssl/bio.h>
#include <openssl/bn.h>
#include <openssl/err.h>
#include <openssl/evp.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/rand.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>

#include "services/pki/access_documents.h"

namespace btrl::pki {
namespace {

template <typename T, void (*F)(T*)>
struct Deleter {
  void operator()(T* p) const { F(p); }
};
template <typename T, void (*F)(T*)>
using Ptr = std::unique_ptr<T, Deleter<T, F>>;

void FreeBio(BIO* b) { BIO_free_all(b); }
using BioPtr = Ptr<BIO, FreeBio>;
using KeyPtr = Ptr<EVP_PKEY, EVP_PKEY_free>;
using CertPtr = Ptr<X509, X509_free>;
using CrlPtr = Ptr<X509_CRL, X509_CRL_free>;
using StorePtr = Ptr<X509_STORE, X509_STORE_free>;
using StoreCtxPtr = Ptr<X509_STORE_CTX, X509_STORE_CTX_free>;
using Pkcs7Ptr = Ptr<PKCS7, PKCS7_free>;
using ExtPtr = Ptr<X509_EXTENSION, X509_EXTENSION_free>;
using BnPtr = Ptr<BIGNUM, BN_free>;
using AsnIntPtr = Ptr<ASN1_INTEGER, ASN1_INTEGER_free>;
using AsnTimePtr = Ptr<ASN1_TIME, ASN1_TIME_free>;

// OpenSSL's queued errors, oldest first, as one line (and clears the queue).
std::string SslErrors() {
  std::string out;
  unsigned long e;
  char buf[256];
  while ((e = ERR_get_error()) != 0) {
    ERR_error_string_n(e, buf, sizeof buf);
    if (!out.empty()) out += "; ";
    out += buf;
  }
  return out.empty() ? "no OpenSSL error queued" : out;
}

Status SslError(const std::string& what) { return InternalError(what + " (" + SslErrors() + ")"); }

std::string BioString(BIO* b) {
  BUF_MEM* mem = nullptr;
  BIO_get_mem_ptr(b, &mem);
  return mem == nullptr ? std::string() : std::string(mem->data, mem->length);
}

BioPtr MemBio() { return BioPtr(BIO_new(BIO_s_mem())); }
BioPtr MemBio(const std::string& s) { return BioPtr(BIO_new_mem_buf(s.data(), static_cast<int>(s.size()))); }

StatusOr<BioPtr> OpenFile(const std::string& path, const char* what) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return NotFoundError(std::string(what) + " " + path + " does not exist");
  BioPtr b(BIO_new_file(path.c_str(), "r"));
  if (!b) return NotFoundError(std::string("cannot read ") + what + " " + path + ": " + std::strerror(errno));
  return b;
}

StatusOr<CertPtr> LoadCert(const std::string& path, const char* what) {
  BTRL_ASSIGN_OR_RETURN(BioPtr b, OpenFile(path, what));
  CertPtr c(PEM_read_bio_X509(b.get(), nullptr, nullptr, nullptr));
  if (!c) return InvalidArgumentError(std::string(what) + " " + path + " is not a PEM certificate (" + SslErrors() + ")");
  return c;
}

StatusOr<KeyPtr> LoadKey(const std::string& path, const char* what) {
  BTRL_ASSIGN_OR_RETURN(BioPtr b, OpenFile(path, what));
  KeyPtr k(PEM_read_bio_PrivateKey(b.get(), nullptr, nullptr, nullptr));
  if (!k) return InvalidArgumentError(std::string(what) + " " + path + " is not a PEM private key (" + SslErrors() + ")");
  return k;
}

StatusOr<KeyPtr> NewEcKey() {
  KeyPtr k(EVP_EC_gen("prime256v1"));
  if (!k) return SslError("cannot generate an EC prime256v1 key");
  return k;
}

std::string Rfc2253(const X509_NAME* name) {
  BioPtr b = MemBio();
  X509_NAME_print_ex(b.get(), name, 0, XN_FLAG_RFC2253 & ~ASN1_STRFLGS_ESC_MSB);
  return BioString(b.get());
}

int64_t AsnTimeToUnix(const ASN1_TIME* t) {
  std::tm tm{};
  if (ASN1_TIME_to_tm(t, &tm) != 1) return 0;
  return static_cast<int64_t>(timegm(&tm));
}

std::string SerialHex(const ASN1_INTEGER* serial) {
  BnPtr bn(ASN1_INTEGER_to_BN(serial, nullptr));
  if (!bn) return "";
  char* hex = BN_bn2hex(bn.get());
  std::string s = hex;
  OPENSSL_free(hex);
  return s;
}

CertificateInfo InfoOf(X509* c) {
  CertificateInfo info;
  info.subject = Rfc2253(X509_get_subject_name(c));
  info.serial_hex = SerialHex(X509_get0_serialNumber(c));
  info.not_before = AsnTimeToUnix(X509_get0_notBefore(c));
  info.not_after = AsnTimeToUnix(X509_get0_notAfter(c));
  return info;
}

// A random positive 63-bit serial number: unique per issue without keeping a counter.
StatusOr<AsnIntPtr> RandomSerial() {
  unsigned char bytes[8];
  if (RAND_bytes(bytes, sizeof bytes) != 1) return SslError("RAND_bytes");
  bytes[0] &= 0x7f;
  bytes[0] |= 0x01;  // never zero, never shorter than 8 bytes
  BnPtr bn(BN_bin2bn(bytes, sizeof bytes, nullptr));
  AsnIntPtr serial(bn ? BN_to_ASN1_INTEGER(bn.get(), nullptr) : nullptr);
  if (!serial) return SslError("cannot make a serial number");
  return serial;
}

Status AddExtension(X509* cert, X509* issuer, int nid, const char* value) {
  X509V3_CTX ctx;
  X509V3_set_ctx_nodb(&ctx);
  X509V3_set_ctx(&ctx, issuer, cert, nullptr, nullptr, 0);
  ExtPtr ext(X509V3_EXT_conf_nid(nullptr, &ctx, nid, value));
  if (!ext || X509_add_ext(cert, ext.get(), -1) != 1) {
    return SslError(std::string("cannot add the extension ") + OBJ_nid2sn(nid) + "=" + value);
  }
  return Status::Ok();
}

std::string ToPem(X509* c) {
  BioPtr b = MemBio();
  PEM_write_bio_X509(b.get(), c);
  return BioString(b.get());
}

// The subject "CN=<cn>,O=btrl" (RFC 2253 order: O is the first RDN in the DER).
Status SetName(X509_NAME* name, const std::string& cn) {
  const auto* o = reinterpret_cast<const unsigned char*>("btrl");
  const auto* c = reinterpret_cast<const unsigned char*>(cn.c_str());
  if (X509_NAME_add_entry_by_txt(name, "O", MBSTRING_UTF8, o, -1, -1, 0) != 1 ||
      X509_NAME_add_entry_by_txt(name, "CN", MBSTRING_UTF8, c, -1, -1, 0) != 1) {
    return SslError("cannot set the subject name CN=" + cn);
  }
  return Status::Ok();
}

// A certificate for `key` named `cn`, signed by `issuer_key` (the issuer's certificate, or null
// for a self-signed one), valid [not_before, not_before + days].
StatusOr<CertPtr> MakeCert(EVP_PKEY* key, const std::string& cn, X509* issuer, EVP_PKEY* issuer_key,
                           int64_t not_before, int days, bool is_ca) {
  CertPtr cert(X509_new());
  if (!cert) return SslError("X509_new");
  BTRL_ASSIGN_OR_RETURN(AsnIntPtr serial, RandomSerial());
  X509_set_version(cert.get(), 2);  // v3
  X509_set_serialNumber(cert.get(), serial.get());
  const std::time_t nb = static_cast<std::time_t>(not_before);
  if (ASN1_TIME_set(X509_getm_notBefore(cert.get()), nb) == nullptr ||
      ASN1_TIME_adj(X509_getm_notAfter(cert.get()), nb, days, 0) == nullptr) {
    return SslError("cannot set the validity");
  }
  X509_set_pubkey(cert.get(), key);
  BTRL_RETURN_IF_ERROR(SetName(X509_get_subject_name(cert.get()), cn));
  X509_set_issuer_name(cert.get(), issuer != nullptr ? X509_get_subject_name(issuer) : X509_get_subject_name(cert.get()));
  X509* ext_issuer = issuer != nullptr ? issuer : cert.get();
  if (is_ca) {
    BTRL_RETURN_IF_ERROR(AddExtension(cert.get(), ext_issuer, NID_basic_constraints, "critical,CA:TRUE"));
    BTRL_RETURN_IF_ERROR(AddExtension(cert.get(), ext_issuer, NID_key_usage, "critical,keyCertSign,cRLSign,digitalSignature"));
  } else {
    BTRL_RETURN_IF_ERROR(AddExtension(cert.get(), ext_issuer, NID_basic_constraints, "critical,CA:FALSE"));
    BTRL_RETURN_IF_ERROR(AddExtension(cert.get(), ext_issuer, NID_key_usage, "critical,digitalSignature,keyAgreement"));
  }
  BTRL_RETURN_IF_ERROR(AddExtension(cert.get(), ext_issuer, NID_subject_key_identifier, "hash"));
  // Fast DDS accepts only ecdsa-with-SHA256 (or RSA) signature algorithms.
  if (X509_sign(cert.get(), issuer_key, EVP_sha256()) == 0) return SslError("cannot sign the certificate of " + cn);
  return cert;
}

}  // namespace

struct CertificateAuthority::Impl {
  KeyPtr key;
  CertPtr cert;
};

CertificateAuthority::CertificateAuthority(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
CertificateAuthority::~CertificateAuthority() = default;

StatusOr<std::unique_ptr<CertificateAuthority>> CertificateAuthority::Create(const std::string& common_name,
                                                                             int days) {
  if (days < 1) return InvalidArgumentError("a CA must be valid for at least 1 day, got " + std::to_string(days));
  auto impl = std::make_unique<Impl>();
  BTRL_ASSIGN_OR_RETURN(impl->key, NewEcKey());
  const int64_t now = static_cast<int64_t>(std::time(nullptr));
  BTRL_ASSIGN_OR_RETURN(impl->cert, MakeCert(impl->key.get(), common_name, nullptr, impl->key.get(),
                                             now - 300, days, /*is_ca=*/true));
  return std::unique_ptr<CertificateAuthority>(new CertificateAuthority(std::move(impl)));
}

StatusOr<std::unique_ptr<CertificateAuthority>> CertificateAuthority::Load(const std::string& key_file,
                                                                           const std::string& cert_file) {
  auto impl = std::make_unique<Impl>();
  BTRL_ASSIGN_OR_RETURN(impl->key, LoadKey(key_file, "CA private key"));
  BTRL_ASSIGN_OR_RETURN(impl->cert, LoadCert(cert_file, "CA certificate"));
  if (X509_check_private_key(impl->cert.get(), impl->key.get()) != 1) {
    ERR_clear_error();
    return InvalidArgumentError("CA private key " + key_file + " does not belong to the CA certificate " + cert_file);
  }
  return std::unique_ptr<CertificateAuthority>(new CertificateAuthority(std::move(impl)));
}

std::string CertificateAuthority::KeyPem() const {
  BioPtr b = MemBio();
  PEM_write_bio_PrivateKey(b.get(), impl_->key.get(), nullptr, nullptr, 0, nullptr, nullptr);
  return BioString(b.get());
}

std::string CertificateAuthority::CertPem() const { return ToPem(impl_->cert.get()); }

StatusOr<IssuedIdentity> CertificateAuthority::Issue(const std::string& common_name, int64_t not_before, int days) {
  if (days < 0) return InvalidArgumentError("--days must be >= 0, got " + std::to_string(days));
  BTRL_ASSIGN_OR_RETURN(KeyPtr key, NewEcKey());
  BTRL_ASSIGN_OR_RETURN(CertPtr cert, MakeCert(key.get(), common_name, impl_->cert.get(), impl_->key.get(),
                                               not_before, days, /*is_ca=*/false));
  IssuedIdentity out;
  BioPtr kb = MemBio();
  PEM_write_bio_PrivateKey(kb.get(), key.get(), nullptr, nullptr, 0, nullptr, nullptr);
  out.key_pem = BioString(kb.get());
  out.cert_pem = ToPem(cert.get());
  out.info = InfoOf(cert.get());
  return out;
}

StatusOr<std::string> CertificateAuthority::SignSmime(const std::string& text) {
  const int flags = PKCS7_TEXT | PKCS7_DETACHED | PKCS7_STREAM;
  BioPtr in = MemBio(text);
  Pkcs7Ptr p7(PKCS7_sign(impl_->cert.get(), impl_->key.get(), nullptr, in.get(), flags));
  if (!p7) return SslError("PKCS7_sign");
  BioPtr out = MemBio();
  // With PKCS7_STREAM the data is read (and signed) while the S/MIME message is written.
  if (SMIME_write_PKCS7(out.get(), p7.get(), in.get(), flags) != 1) return SslError("SMIME_write_PKCS7");
  return BioString(out.get());
}

StatusOr<std::string> CertificateAuthority::MakeCrl(const std::vector<std::string>& revoked_serials_hex, int days) {
  CrlPtr crl(X509_CRL_new());
  if (!crl) return SslError("X509_CRL_new");
  X509_CRL_set_version(crl.get(), 1);  // v2
  X509_CRL_set_issuer_name(crl.get(), X509_get_subject_name(impl_->cert.get()));
  const std::time_t now = std::time(nullptr);
  AsnTimePtr last(ASN1_TIME_set(nullptr, now - 60)), next(ASN1_TIME_adj(nullptr, now, days, 0));
  if (!last || !next || X509_CRL_set1_lastUpdate(crl.get(), last.get()) != 1 ||
      X509_CRL_set1_nextUpdate(crl.get(), next.get()) != 1) {
    return SslError("cannot set the CRL's update times");
  }
  for (const auto& hex : revoked_serials_hex) {
    BIGNUM* raw = nullptr;
    if (BN_hex2bn(&raw, hex.c_str()) == 0) return InvalidArgumentError("bad serial number '" + hex + "'");
    BnPtr bn(raw);
    AsnIntPtr serial(BN_to_ASN1_INTEGER(bn.get(), nullptr));
    X509_REVOKED* r = X509_REVOKED_new();
    if (r == nullptr || serial == nullptr || X509_REVOKED_set_serialNumber(r, serial.get()) != 1 ||
        X509_REVOKED_set_revocationDate(r, last.get()) != 1 || X509_CRL_add0_revoked(crl.get(), r) != 1) {
      X509_REVOKED_free(r);
      return SslError("cannot add serial " + hex + " to the CRL");
    }
  }
  X509_CRL_sort(crl.get());
  if (X509_CRL_sign(crl.get(), impl_->key.get(), EVP_sha256()) == 0) return SslError("X509_CRL_sign");
  BioPtr out = MemBio();
  PEM_write_bio_X509_CRL(out.get(), crl.get());
  return BioString(out.get());
}

StatusOr<CertificateInfo> ReadCertificate(const std::string& cert_file) {
  BTRL_ASSIGN_OR_RETURN(CertPtr c, LoadCert(cert_file, "certificate"));
  return InfoOf(c.get());
}

Status VerifyIdentity(const std::string& ca_file, const std::string& crl_file, const std::string& cert_file,
                      const std::string& key_file) {
  BTRL_ASSIGN_OR_RETURN(CertPtr ca, LoadCert(ca_file, "identity CA certificate"));
  BTRL_ASSIGN_OR_RETURN(CertPtr cert, LoadCert(cert_file, "identity certificate"));
  StorePtr store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca.get());
  unsigned long flags = 0;
  if (!crl_file.empty()) {
    BTRL_ASSIGN_OR_RETURN(BioPtr b, OpenFile(crl_file, "certificate revocation list"));
    CrlPtr crl(PEM_read_bio_X509_CRL(b.get(), nullptr, nullptr, nullptr));
    if (!crl) return InvalidArgumentError("certificate revocation list " + crl_file + " is not a PEM CRL (" + SslErrors() + ")");
    X509_STORE_add_crl(store.get(), crl.get());
    flags |= X509_V_FLAG_CRL_CHECK;
  }
  StoreCtxPtr ctx(X509_STORE_CTX_new());
  X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr);
  X509_STORE_CTX_set_flags(ctx.get(), flags);
  if (X509_verify_cert(ctx.get()) != 1) {
    const int err = X509_STORE_CTX_get_error(ctx.get());
    ERR_clear_error();
    const CertificateInfo info = InfoOf(cert.get());
    std::string why = X509_verify_cert_error_string(err);
    if (err == X509_V_ERR_CERT_HAS_EXPIRED) {
      why = "expired on " + XmlDateTime(info.not_after) + " UTC";
    } else if (err == X509_V_ERR_CERT_REVOKED) {
      why = "revoked (serial " + info.serial_hex + " is in " + crl_file + ")";
    } else if (err == X509_V_ERR_UNABLE_TO_GET_ISSUER_CERT_LOCALLY || err == X509_V_ERR_CERT_SIGNATURE_FAILURE) {
      why = "not issued by the CA in " + ca_file + " (" + why + ")";
    }
    return FailedPreconditionError("identity certificate " + cert_file + " (" + info.subject + ") is refused: " + why);
  }
  if (!key_file.empty()) {
    BTRL_ASSIGN_OR_RETURN(KeyPtr key, LoadKey(key_file, "private key"));
    if (X509_check_private_key(cert.get(), key.get()) != 1) {
      ERR_clear_error();
      return InvalidArgumentError("private key " + key_file + " does not belong to the certificate " + cert_file);
    }
  }
  return Status::Ok();
}

StatusOr<std::string> VerifySmimeFile(const std::string& ca_file, const std::string& signed_file) {
  BTRL_ASSIGN_OR_RETURN(CertPtr ca, LoadCert(ca_file, "permissions CA certificate"));
  BTRL_ASSIGN_OR_RETURN(BioPtr in, OpenFile(signed_file, "signed document"));
  BIO* raw_data = nullptr;
  Pkcs7Ptr p7(SMIME_read_PKCS7(in.get(), &raw_data));
  BioPtr data(raw_data);
  if (!p7) return InvalidArgumentError("signed document " + signed_file + " is not S/MIME (" + SslErrors() + ")");
  StorePtr store(X509_STORE_new());
  X509_STORE_add_cert(store.get(), ca.get());
  BioPtr out = MemBio();
  if (PKCS7_verify(p7.get(), nullptr, store.get(), data.get(), out.get(), PKCS7_TEXT) != 1) {
    return FailedPreconditionError("signed document " + signed_file + " is not signed by the CA in " + ca_file + " (" +
                                   SslErrors() + ")");
  }
  return BioString(out.get());
}

Status WriteFileAtomically(const std::string& path, const std::string& content, unsigned mode) {
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, mode);
  if (fd < 0) return InternalError("cannot write " + tmp + ": " + std::strerror(errno));
  ::fchmod(fd, mode);
  size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string err = std::strerror(errno);
      ::close(fd);
      return InternalError("cannot write " + tmp + ": " + err);
    }
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) return InternalError("cannot write " + tmp + ": " + std::strerror(errno));
  if (::rename(tmp.c_str(), path.c_str()) != 0) return InternalError("cannot rename " + tmp + " to " + path + ": " + std::strerror(errno));
  return Status::Ok();
}

}  // namespace btrl::pki
