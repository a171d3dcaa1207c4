#include "services/pki/pki_directory.h"

#include <sys/stat.h>

#include <cctype>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <random>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "services/pki/access_documents.h"
#include "services/pki/certificate_authority.h"
#include "services/pki/pki_layout.h"

namespace btrl::pki {
namespace {

namespace fs = std::filesystem;

constexpr int kCrlDays = 365;
constexpr int64_t kClockSkewS = 300;

bool Exists(const std::string& path) {
  std::error_code ec;
  return fs::exists(path, ec);
}

Status MakeDir(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return InternalError("cannot create directory " + dir + ": " + ec.message());
  ::chmod(dir.c_str(), 0700);
  return Status::Ok();
}

StatusOr<std::string> ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return NotFoundError("cannot read " + path + ": " + std::strerror(errno));
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

Status RequireCa(const std::string& dir) {
  for (const auto& f : {layout::CaKey(dir), layout::CaCert(dir), layout::Crl(dir), layout::Registry(dir)}) {
    if (!Exists(f)) {
      return NotFoundError(dir + " is not a btrl PKI directory (" + f + " is missing; run `btrl pki init " + dir + "`)");
    }
  }
  return Status::Ok();
}

std::string RegistryText(const std::vector<IssuedEntry>& entries) {
  std::ostringstream s;
  s << "# serial\tname\trole\tnot_after\tstatus\n";
  for (const auto& e : entries) {
    s << e.serial_hex << '\t' << e.name << '\t' << e.role << '\t' << e.not_after << '\t'
      << (e.revoked ? "revoked" : "valid") << '\n';
  }
  return s.str();
}

Status WriteCrl(CertificateAuthority& ca, const std::string& dir, const std::vector<IssuedEntry>& entries) {
  std::vector<std::string> revoked;
  for (const auto& e : entries) {
    if (e.revoked) revoked.push_back(e.serial_hex);
  }
  BTRL_ASSIGN_OR_RETURN(std::string crl, ca.MakeCrl(revoked, kCrlDays));
  return WriteFileAtomically(layout::Crl(dir), crl, 0644);
}

}  // namespace

Status ValidateIdentityName(const std::string& name) {
  bool ok = !name.empty() && name.size() <= 64 && std::isalnum(static_cast<unsigned char>(name[0]));
  for (char c : name) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-')) ok = false;
  }
  if (!ok) {
    return InvalidArgumentError("identity name '" + name +
                                "' must be 1-64 of [A-Za-z0-9._-] starting with a letter or digit");
  }
  return Status::Ok();
}

Status InitPki(const std::string& dir, const InitOptions& options) {
  if (dir.empty()) return InvalidArgumentError("the PKI directory must not be empty");
  if (Exists(layout::CaKey(dir))) {
    return AlreadyExistsError(dir + " already holds a CA (" + layout::CaKey(dir) + "); use another directory");
  }
  // Everything is made in memory first, so a failure writes nothing.
  // A random tag tells two sweeps' CAs apart in logs (trust is by key, not by name).
  std::random_device rd;
  std::ostringstream cn;
  cn << "btrl sweep CA " << std::hex << rd();
  BTRL_ASSIGN_OR_RETURN(auto ca, CertificateAuthority::Create(cn.str(), options.ca_days));
  const std::string governance = GovernanceXml(GovernanceOptions{});
  BTRL_ASSIGN_OR_RETURN(std::string governance_signed, ca->SignSmime(governance));
  BTRL_ASSIGN_OR_RETURN(std::string crl, ca->MakeCrl({}, kCrlDays));
  BTRL_RETURN_IF_ERROR(MakeDir(dir));
  BTRL_RETURN_IF_ERROR(MakeDir(dir + "/identities"));
  BTRL_RETURN_IF_ERROR(WriteFileAtomically(layout::CaCert(dir), ca->CertPem(), 0644));
  BTRL_RETURN_IF_ERROR(WriteFileAtomically(layout::Governance(dir), governance, 0644));
  BTRL_RETURN_IF_ERROR(WriteFileAtomically(layout::GovernanceSigned(dir), governance_signed, 0644));
  BTRL_RETURN_IF_ERROR(WriteFileAtomically(layout::Crl(dir), crl, 0644));
  BTRL_RETURN_IF_ERROR(WriteFileAtomically(layout::Registry(dir), RegistryText({}), 0644));
  // The key last: its presence marks a complete directory.
  return WriteFileAtomically(layout::CaKey(dir), ca->KeyPem(), 0600);
}

StatusOr<std::vector<IssuedEntry>> ListIdentities(const std::string& dir) {
  BTRL_ASSIGN_OR_RETURN(std::string text, ReadFile(layout::Registry(dir)));
  std::vector<IssuedEntry> out;
  std::istringstream lines(text);
  std::string line;
  int n = 0;
  while (std::getline(lines, line)) {
    ++n;
    if (line.empty() || line[0] == '#') continue;
    std::istringstream f(line);
    IssuedEntry e;
    std::string status;
    if (!(f >> e.serial_hex >> e.name >> e.role >> e.not_after >> status) ||
        (status != "valid" && status != "revoked")) {
      return DataLossError(layout::Registry(dir) + ":" + std::to_string(n) + ": malformed registry line '" + line + "'");
    }
    e.revoked = status == "revoked";
    out.push_back(e);
  }
  return out;
}

StatusOr<IssuedEntry> IssueIdentity(const std::string& dir, const std::string& name, const IssueOptions& options) {
  BTRL_RETURN_IF_ERROR(ValidateIdentityName(name));
  if (options.days < 0) return InvalidArgumentError("--days must be >= 0, got " + std::to_string(options.days));
  BTRL_RETURN_IF_ERROR(RequireCa(dir));
  BTRL_ASSIGN_OR_RETURN(auto entries, ListIdentities(dir));
  for (const auto& e : entries) {
    if (e.name == name && !e.revoked) {
      return AlreadyExistsError(name + " already has a valid certificate (serial " + e.serial_hex +
                                "); revoke it first (`btrl pki revoke " + dir + " " + name + "`)");
    }
  }
  BTRL_ASSIGN_OR_RETURN(auto ca, CertificateAuthority::Load(layout::CaKey(dir), layout::CaCert(dir)));
  const int64_t not_before = static_cast<int64_t>(std::time(nullptr)) - kClockSkewS;
  BTRL_ASSIGN_OR_RETURN(IssuedIdentity id, ca->Issue(name, not_before, options.days));
  PermissionsOptions p;
  p.subject_name = id.info.subject;
  p.grant_name = name + "_" + RoleName(options.role);
  p.not_before = id.info.not_before;
  p.not_after = id.info.not_after;
  p.role = options.role;
  const std::string permissions = PermissionsXml(p);
  BTRL_ASSIGN_OR_RETURN(std::string permissions_signed, ca->SignSmime(permissions));

  BTRL_RETURN_IF_ERROR(MakeDir(layout::IdentityDir(dir, name)));
  BTRL_RETURN_IF_ERROR(WriteFileAtomically(layout::Key(dir, name), id.key_pem, 0600));
  BTRL_RETURN_IF_ERROR(WriteFileAtomically(layout::Cert(dir, name), id.cert_pem, 0644));
  BTRL_RETURN_IF_ERROR(WriteFileAtomically(layout::Permissions(dir, name), permissions, 0644));
  BTRL_RETURN_IF_ERROR(WriteFileAtomically(layout::PermissionsSigned(dir, name), permissions_signed, 0644));
  IssuedEntry e;
  e.serial_hex = id.info.serial_hex;
  e.name = name;
  e.role = RoleName(options.role);
  e.not_after = id.info.not_after;
  entries.push_back(e);
  BTRL_RETURN_IF_ERROR(WriteFileAtomically(layout::Registry(dir), RegistryText(entries), 0644));
  return e;
}

StatusOr<IssuedEntry> RevokeIdentity(const std::string& dir, const std::string& name) {
  BTRL_RETURN_IF_ERROR(ValidateIdentityName(name));
  BTRL_RETURN_IF_ERROR(RequireCa(dir));
  BTRL_ASSIGN_OR_RETURN(auto entries, ListIdentities(dir));
  IssuedEntry* current = nullptr;
  for (auto& e : entries) {
    if (e.name == name && !e.revoked) current = &e;
  }
  if (current == nullptr) {
    return NotFoundError("no valid certificate named '" + name + "' in " + layout::Registry(dir));
  }
  current->revoked = true;
  const IssuedEntry revoked = *current;
  BTRL_ASSIGN_OR_RETURN(auto ca, CertificateAuthority::Load(layout::CaKey(dir), layout::CaCert(dir)));
  BTRL_RETURN_IF_ERROR(WriteCrl(*ca, dir, entries));
  BTRL_RETURN_IF_ERROR(WriteFileAtomically(layout::Registry(dir), RegistryText(entries), 0644));
  return revoked;
}

}  // namespace btrl::pki
