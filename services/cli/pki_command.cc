// `btrl pki`: a sweep's DDS-Security PKI (services/pki): the CA and signed governance, each
// process's identity certificate and signed permissions for its role, revocation through the CA's
// CRL, a listing, and the check a participant's files get before Fast DDS uses them
// (services/common/dds_security.h).
#include <cstdio>
#include <ctime>

#include "services/cli/commands.h"
#include "services/cli/flags.h"
#include "services/common/dds_security.h"
#include "services/pki/access_documents.h"
#include "services/pki/pki_directory.h"
#include "services/pki/pki_layout.h"

namespace btrl::cli {
namespace {

constexpr const char* kActions = "init | issue | revoke | list | check";

int Init(const std::vector<std::string>& pos, int ca_days) {
  if (pos.size() != 2) return Fail("pki", "usage: btrl pki init DIR", 2);
  const std::string& dir = pos[1];
  if (Status s = pki::InitPki(dir, {ca_days}); !s.ok()) return FailWith("pki", s);
  std::printf("created the CA %s, the signed governance %s and the CRL %s\n", pki::layout::CaCert(dir).c_str(),
              pki::layout::GovernanceSigned(dir).c_str(), pki::layout::Crl(dir).c_str());
  std::printf("the CA key %s signs everything: keep it on this host only\n", pki::layout::CaKey(dir).c_str());
  return 0;
}

int Issue(const std::vector<std::string>& pos, const std::string& role_name, int days) {
  if (pos.size() != 3) return Fail("pki", "usage: btrl pki issue DIR NAME --role scheduler|learner|worker|reader", 2);
  if (role_name.empty()) return Fail("pki", "--role is required (scheduler, learner, worker or reader)", 2);
  auto role = pki::RoleFromName(role_name);
  if (!role.ok()) return FailWith("pki", role.status());
  auto e = pki::IssueIdentity(pos[1], pos[2], {*role, days});
  if (!e.ok()) return FailWith("pki", e.status());
  std::printf("issued %s (role %s, serial %s, valid until %s UTC): %s\n", e->name.c_str(), e->role.c_str(),
              e->serial_hex.c_str(), pki::XmlDateTime(e->not_after).c_str(),
              pki::layout::IdentityDir(pos[1], pos[2]).c_str());
  const auto grants = pki::GrantsFor(*role);
  std::printf("  publish:  ");
  for (const auto& t : grants.publish) std::printf("%s ", t.c_str());
  std::printf("\n  subscribe:");
  for (const auto& t : grants.subscribe) std::printf(" %s", t.c_str());
  std::printf("\n");
  return 0;
}

int Revoke(const std::vector<std::string>& pos) {
  if (pos.size() != 3) return Fail("pki", "usage: btrl pki revoke DIR NAME", 2);
  auto e = pki::RevokeIdentity(pos[1], pos[2]);
  if (!e.ok()) return FailWith("pki", e.status());
  std::printf("revoked %s (serial %s) in %s\n", e->name.c_str(), e->serial_hex.c_str(),
              pki::layout::Crl(pos[1]).c_str());
  std::printf("participants load the CRL when they start: restart the sweep's processes (copy %s to "
              "every host first)\n",
              pki::layout::Crl(pos[1]).c_str());
  return 0;
}

int List(const std::vector<std::string>& pos) {
  if (pos.size() != 2) return Fail("pki", "usage: btrl pki list DIR", 2);
  auto entries = pki::ListIdentities(pos[1]);
  if (!entries.ok()) return FailWith("pki", entries.status());
  const int64_t now = static_cast<int64_t>(std::time(nullptr));
  std::printf("%-24s %-10s %-18s %-20s %s\n", "name", "role", "serial", "not_after (UTC)", "status");
  for (const auto& e : *entries) {
    const char* status = e.revoked ? "revoked" : (e.not_after < now ? "expired" : "valid");
    std::printf("%-24s %-10s %-18s %-20s %s\n", e.name.c_str(), e.role.c_str(), e.serial_hex.c_str(),
                pki::XmlDateTime(e.not_after).c_str(), status);
  }
  return 0;
}

int Check(const std::vector<std::string>& pos) {
  if (pos.size() != 3) return Fail("pki", "usage: btrl pki check DIR NAME", 2);
  const auto files = dds::LocateSecurityFiles(pos[1], pos[2]);
  if (Status s = dds::VerifySecurityFiles(files); !s.ok()) return FailWith("pki", s);
  std::printf("%s: ok (certificate, key, CRL, signed governance and permissions)\n", pos[2].c_str());
  const auto policy = dds::SecurityProperties(files);
  for (const auto& p : policy.properties()) {
    std::printf("  %s = %s\n", p.name().c_str(), p.value().c_str());
  }
  return 0;
}

}  // namespace

int PkiCommand(const std::vector<std::string>& args) {
  std::string role;
  int days = 365, ca_days = 3650;
  Flags f("pki", std::string("pki <") + kActions + "> DIR [NAME] [flags]\n"
                 "  init DIR           a new CA (EC P-256), the sweep's signed governance and an empty CRL\n"
                 "  issue DIR NAME     NAME's key, certificate and signed permissions for --role\n"
                 "  revoke DIR NAME    put NAME's certificate on the CA's CRL\n"
                 "  list DIR           the identities issued, with role, expiry and status\n"
                 "  check DIR NAME     verify NAME's files as a participant would load them; print the "
                 "Fast DDS properties");
  f.String("role", &role, "issue: scheduler | learner | worker | reader");
  f.Int("days", &days, "issue: validity in days (0: already expired, for tests)");
  f.Int("ca-days", &ca_days, "init: the CA certificate's validity in days");
  if (auto exit_code = f.ParseCommandLine(args)) return *exit_code;
  const auto& pos = f.positional();
  if (pos.empty()) return Fail("pki", std::string("say what to do: ") + kActions, 2);
  const std::string& action = pos[0];
  if (action == "init") return Init(pos, ca_days);
  if (action == "issue") return Issue(pos, role, days);
  if (action == "revoke") return Revoke(pos);
  if (action == "list") return List(pos);
  if (action == "check") return Check(pos);
  return Fail("pki", "unknown action '" + action + "' (" + kActions + ")", 2);
}

}  // namespace btrl::cli
