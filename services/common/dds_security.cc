#include "services/common/dds_security.h"

#include <unistd.h>

#include <filesystem>

#include "services/pki/certificate_authority.h"
#include "services/pki/pki_layout.h"

namespace btrl::dds {
namespace {

namespace layout = btrl::pki::layout;

std::string Uri(const std::string& path) { return "file://" + path; }

Status CheckOne(const std::string& path, const char* what, const std::string& how) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return NotFoundError(std::string("DDS-Security: the ") + what + " " + path + " is missing (" + how + ")");
  }
  if (::access(path.c_str(), R_OK) != 0) {
    return NotFoundError(std::string("DDS-Security: the ") + what + " " + path + " is not readable");
  }
  return Status::Ok();
}

}  // namespace

SecurityFiles LocateSecurityFiles(const std::string& dir, const std::string& name) {
  std::error_code ec;
  std::string abs = std::filesystem::absolute(dir, ec).lexically_normal().string();
  if (ec || abs.empty()) abs = dir;
  while (abs.size() > 1 && abs.back() == '/') abs.pop_back();
  SecurityFiles f;
  f.identity_ca = layout::CaCert(abs);
  f.identity_crl = layout::Crl(abs);
  f.certificate = layout::Cert(abs, name);
  f.private_key = layout::Key(abs, name);
  f.permissions_ca = layout::CaCert(abs);
  f.governance = layout::GovernanceSigned(abs);
  f.permissions = layout::PermissionsSigned(abs, name);
  return f;
}

Status CheckSecurityFilesExist(const SecurityFiles& f) {
  const std::string init = "made by `btrl pki init DIR`";
  const std::string issue = "made by `btrl pki issue DIR NAME --role ...`";
  BTRL_RETURN_IF_ERROR(CheckOne(f.identity_ca, "identity CA certificate", init));
  BTRL_RETURN_IF_ERROR(CheckOne(f.identity_crl, "certificate revocation list", init));
  BTRL_RETURN_IF_ERROR(CheckOne(f.governance, "signed governance", init));
  BTRL_RETURN_IF_ERROR(CheckOne(f.certificate, "identity certificate", issue));
  BTRL_RETURN_IF_ERROR(CheckOne(f.private_key, "private key", issue));
  BTRL_RETURN_IF_ERROR(CheckOne(f.permissions, "signed permissions", issue));
  return Status::Ok();
}

Status VerifySecurityFiles(const SecurityFiles& f) {
  BTRL_RETURN_IF_ERROR(CheckSecurityFilesExist(f));
  BTRL_RETURN_IF_ERROR(pki::VerifyIdentity(f.identity_ca, f.identity_crl, f.certificate, f.private_key)
                           .WithContext("DDS-Security"));
  auto g = pki::VerifySmimeFile(f.permissions_ca, f.governance);
  if (!g.ok()) return g.status().WithContext("DDS-Security");
  auto p = pki::VerifySmimeFile(f.permissions_ca, f.permissions);
  if (!p.ok()) return p.status().WithContext("DDS-Security");
  return Status::Ok();
}

eprosima::fastrtps::rtps::PropertyPolicy SecurityProperties(const SecurityFiles& f, bool with_crl) {
  eprosima::fastrtps::rtps::PropertyPolicy policy;
  auto& p = policy.properties();
  p.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", Uri(f.identity_ca));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", Uri(f.certificate));
  if (with_crl) p.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_crl", Uri(f.identity_crl));
  p.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", Uri(f.private_key));
  p.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", Uri(f.permissions_ca));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", Uri(f.governance));
  p.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", Uri(f.permissions));
  p.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  return policy;
}

Status EnableSecurity(const std::string& dir, const std::string& name,
                      eprosima::fastdds::dds::DomainParticipantQos* qos) {
  const SecurityFiles files = LocateSecurityFiles(dir, name);
  BTRL_RETURN_IF_ERROR(VerifySecurityFiles(files));
  const auto policy = SecurityProperties(files);
  for (const auto& prop : policy.properties()) qos->properties().properties().push_back(prop);
  return Status::Ok();
}

}  // namespace btrl::dds
