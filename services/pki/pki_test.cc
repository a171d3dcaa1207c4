#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <cstring>
#include <fstream>
#include <sstream>

#include "services/common/topics.h"
#include "services/pki/access_documents.h"
#include "services/pki/certificate_authority.h"
#include "services/pki/pki_directory.h"
#include "services/pki/pki_layout.h"
#include "services/pki/roles.h"

namespace btrl::pki {
namespace {

namespace fs = std::filesystem;
namespace topics = btrl::dds::topics;

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class PkiDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("btrl_pki_test_" + std::to_string(getpid()));
    fs::remove_all(root_);
    dir_ = (root_ / "pki").string();
    ASSERT_TRUE(InitPki(dir_, {}).ok());
  }
  void TearDown() override { fs::remove_all(root_); }

  Status Verify(const std::string& name, bool with_crl = true) {
    return VerifyIdentity(layout::CaCert(dir_), with_crl ? layout::Crl(dir_) : "", layout::Cert(dir_, name),
                          layout::Key(dir_, name));
  }

  fs::path root_;
  std::string dir_;
};

TEST(RolesTest, WorkerPublishesTransitionsButNeverWeightsOrControl) {
  const TopicGrants g = GrantsFor(Role::kWorker);
  EXPECT_TRUE(MayPublish(g, topics::kTransitions));
  EXPECT_TRUE(MayPublish(g, topics::kActRequest));
  EXPECT_TRUE(MayPublish(g, topics::kEpisodeSummary));
  EXPECT_TRUE(MayPublish(g, topics::kWorkerStatus));
  for (const char* t : {topics::kWeights, topics::kAssign, topics::kPlacement, topics::kSweepRequest,
                        topics::kSweepReply, topics::kCheckpointDown, topics::kCheckpointUp, topics::kActReply}) {
    EXPECT_FALSE(MayPublish(g, t)) << t;
  }
  EXPECT_TRUE(MaySubscribe(g, topics::kAssign));
  EXPECT_TRUE(MaySubscribe(g, topics::kActReply));
  EXPECT_TRUE(MaySubscribe(g, topics::kSweepStatus));  // whether the scheduler hears it
  EXPECT_FALSE(MaySubscribe(g, topics::kWeights));
}

TEST(RolesTest, ReaderSubscribesSummariesAndStatusOnlyAndPublishesNothing) {
  const TopicGrants g = GrantsFor(Role::kReader);
  EXPECT_TRUE(g.publish.empty());
  EXPECT_EQ(g.subscribe, (std::vector<std::string>{topics::kEpisodeSummary, topics::kLearnerStatus,
                                                    topics::kSweepStatus, topics::kWorkerStatus}));
  EXPECT_FALSE(MaySubscribe(g, topics::kWeights));
  EXPECT_FALSE(MaySubscribe(g, topics::kTransitions));
}

// Weights are the exception: the learner publishes them, but no process of a sweep at
// max_policy_lag 0 reads them, so no role may (a policy is the sweep's most valuable output).
TEST(RolesTest, EveryTopicButWeightsHasAPublisherAndASubscriberRole) {
  for (Role r : {Role::kScheduler, Role::kLearner, Role::kWorker, Role::kReader}) {
    EXPECT_FALSE(MaySubscribe(GrantsFor(r), topics::kWeights)) << RoleName(r);
  }
  for (const char* t : {topics::kWorkerStatus, topics::kAssign, topics::kActRequest, topics::kActReply,
                        topics::kTransitions, topics::kEpisodeSummary, topics::kLearnerStatus, topics::kPlacement,
                        topics::kCheckpointUp, topics::kCheckpointDown, topics::kSweepRequest,
                        topics::kSweepReply, topics::kSweepStatus}) {
    bool pub = false, sub = false;
    for (Role r : {Role::kScheduler, Role::kLearner, Role::kWorker, Role::kReader}) {
      pub = pub || MayPublish(GrantsFor(r), t);
      sub = sub || MaySubscribe(GrantsFor(r), t);
    }
    EXPECT_TRUE(pub && sub) << t;
  }
  EXPECT_TRUE(MayPublish(GrantsFor(Role::kLearner), topics::kWeights));
  EXPECT_TRUE(MayPublish(GrantsFor(Role::kScheduler), topics::kAssign));
}

TEST(RolesTest, UnknownRoleNamesTheAcceptedOnes) {
  auto r = RoleFromName("admin");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("admin"), std::string::npos);
  EXPECT_NE(r.status().message().find("scheduler, learner, worker or reader"), std::string::npos);
  EXPECT_EQ(*RoleFromName("worker"), Role::kWorker);
}

TEST(AccessDocumentsTest, GovernanceProtectsTheSweepTopics) {
  const std::string g = GovernanceXml({});
  EXPECT_NE(g.find("<allow_unauthenticated_participants>false<"), std::string::npos);
  EXPECT_NE(g.find("<enable_join_access_control>true<"), std::string::npos);
  EXPECT_NE(g.find("<topic_expression>rt/btrl/*</topic_expression>"), std::string::npos);
  EXPECT_NE(g.find("<data_protection_kind>ENCRYPT<"), std::string::npos);
  EXPECT_NE(g.find("<metadata_protection_kind>ENCRYPT<"), std::string::npos);
  EXPECT_NE(g.find("<discovery_protection_kind>ENCRYPT<"), std::string::npos);
}

TEST(AccessDocumentsTest, PermissionsListExactlyTheRoleTopics) {
  PermissionsOptions o;
  o.subject_name = "CN=w1,O=btrl";
  o.grant_name = "w1";
  o.not_before = 0;
  o.not_after = 86400;
  o.role = Role::kWorker;
  const std::string p = PermissionsXml(o);
  EXPECT_NE(p.find("<subject_name>CN=w1,O=btrl</subject_name>"), std::string::npos);
  EXPECT_NE(p.find("<not_before>1970-01-01T00:00:00</not_before>"), std::string::npos);
  EXPECT_NE(p.find("<not_after>1970-01-02T00:00:00</not_after>"), std::string::npos);
  EXPECT_NE(p.find("<topic>rt/btrl/transitions</topic>"), std::string::npos);
  EXPECT_EQ(p.find("rt/btrl/weights"), std::string::npos);
  EXPECT_NE(p.find("<default>DENY</default>"), std::string::npos);
}

TEST_F(PkiDirTest, InitWritesASignedGovernanceAndRefusesASecondCa) {
  for (const auto& f : {layout::CaKey(dir_), layout::CaCert(dir_), layout::GovernanceSigned(dir_), layout::Crl(dir_)}) {
    EXPECT_TRUE(fs::exists(f)) << f;
  }
  EXPECT_EQ(fs::status(layout::CaKey(dir_)).permissions() & fs::perms::all, fs::perms::owner_read | fs::perms::owner_write);
  auto content = VerifySmimeFile(layout::CaCert(dir_), layout::GovernanceSigned(dir_));
  ASSERT_TRUE(content.ok()) << content.status();
  std::string canonical = *content;  // S/MIME text is canonicalised to CRLF line ends
  std::erase(canonical, '\r');
  EXPECT_EQ(canonical, Slurp(layout::Governance(dir_)));
  const std::string smime = Slurp(layout::GovernanceSigned(dir_));
  EXPECT_EQ(smime.rfind("MIME-Version: 1.0", 0), 0u);
  EXPECT_NE(smime.find("multipart/signed"), std::string::npos);
  Status again = InitPki(dir_, {});
  EXPECT_EQ(again.code(), StatusCode::kAlreadyExists);
}

TEST_F(PkiDirTest, IssuedIdentityVerifiesAndCarriesItsSignedPermissions) {
  auto e = IssueIdentity(dir_, "w1", {Role::kWorker, 30});
  ASSERT_TRUE(e.ok()) << e.status();
  EXPECT_TRUE(Verify("w1").ok()) << Verify("w1");
  auto info = ReadCertificate(layout::Cert(dir_, "w1"));
  ASSERT_TRUE(info.ok());
  EXPECT_EQ(info->subject, "CN=w1,O=btrl");
  EXPECT_EQ(info->serial_hex, e->serial_hex);
  EXPECT_NEAR(static_cast<double>(info->not_after - info->not_before), 30.0 * 86400, 1);
  auto perms = VerifySmimeFile(layout::CaCert(dir_), layout::PermissionsSigned(dir_, "w1"));
  ASSERT_TRUE(perms.ok()) << perms.status();
  EXPECT_NE(perms->find("<subject_name>CN=w1,O=btrl</subject_name>"), std::string::npos);
  EXPECT_NE(perms->find("rt/btrl/transitions"), std::string::npos);
  EXPECT_EQ(fs::status(layout::Key(dir_, "w1")).permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write);
  // A second valid certificate for the same name is refused, naming the way out.
  auto twice = IssueIdentity(dir_, "w1", {Role::kWorker, 30});
  ASSERT_EQ(twice.status().code(), StatusCode::kAlreadyExists);
  EXPECT_NE(twice.status().message().find("btrl pki revoke"), std::string::npos);
}

TEST_F(PkiDirTest, BadInputIsRefusedAndNamed) {
  auto bad_name = IssueIdentity(dir_, "../etc", {Role::kWorker, 1});
  ASSERT_EQ(bad_name.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(bad_name.status().message().find("../etc"), std::string::npos);
  EXPECT_FALSE(IssueIdentity(dir_, "w1", {Role::kWorker, -1}).ok());
  auto no_ca = IssueIdentity((root_ / "nowhere").string(), "w1", {Role::kWorker, 1});
  ASSERT_EQ(no_ca.status().code(), StatusCode::kNotFound);
  EXPECT_NE(no_ca.status().message().find("ca.key.pem"), std::string::npos);
  auto revoke_unknown = RevokeIdentity(dir_, "nobody");
  EXPECT_EQ(revoke_unknown.status().code(), StatusCode::kNotFound);
  auto listed = ListIdentities(dir_);
  ASSERT_TRUE(listed.ok());
  EXPECT_TRUE(listed->empty());
}

TEST_F(PkiDirTest, ForeignCaCertificateIsNotIssuedByThisCa) {
  const std::string other = (root_ / "other").string();
  ASSERT_TRUE(InitPki(other, {}).ok());
  ASSERT_TRUE(IssueIdentity(other, "intruder", {Role::kScheduler, 30}).ok());
  Status s = VerifyIdentity(layout::CaCert(dir_), layout::Crl(dir_), layout::Cert(other, "intruder"), "");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("not issued by the CA"), std::string::npos) << s;
  auto forged = VerifySmimeFile(layout::CaCert(dir_), layout::PermissionsSigned(other, "intruder"));
  EXPECT_FALSE(forged.ok());
}

TEST_F(PkiDirTest, ZeroDaysGivesAnExpiredCertificate) {
  ASSERT_TRUE(IssueIdentity(dir_, "old", {Role::kWorker, 0}).ok());
  Status s = Verify("old");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("expired on"), std::string::npos) << s;
}

TEST_F(PkiDirTest, RevokedCertificateIsListedInTheCrlAndCanBeReissued) {
  auto first = IssueIdentity(dir_, "w2", {Role::kWorker, 30});
  ASSERT_TRUE(first.ok());
  auto revoked = RevokeIdentity(dir_, "w2");
  ASSERT_TRUE(revoked.ok()) << revoked.status();
  EXPECT_EQ(revoked->serial_hex, first->serial_hex);
  Status s = Verify("w2");
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("revoked"), std::string::npos) << s;
  EXPECT_TRUE(Verify("w2", /*with_crl=*/false).ok());  // the CRL is what refuses it
  auto second = IssueIdentity(dir_, "w2", {Role::kWorker, 30});
  ASSERT_TRUE(second.ok()) << second.status();
  EXPECT_NE(second->serial_hex, first->serial_hex);
  EXPECT_TRUE(Verify("w2").ok());
  auto listed = ListIdentities(dir_);
  ASSERT_TRUE(listed.ok());
  ASSERT_EQ(listed->size(), 2u);
  EXPECT_TRUE((*listed)[0].revoked);
  EXPECT_FALSE((*listed)[1].revoked);
}

TEST_F(PkiDirTest, TamperedPermissionsFailTheSignatureCheck) {
  ASSERT_TRUE(IssueIdentity(dir_, "r1", {Role::kReader, 30}).ok());
  const std::string path = layout::PermissionsSigned(dir_, "r1");
  std::string text = Slurp(path);
  const size_t at = text.find("rt/btrl/sweep/status");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, std::strlen("rt/btrl/sweep/status"), "rt/btrl/weights");
  ASSERT_TRUE(WriteFileAtomically(path, text, 0644).ok());
  auto v = VerifySmimeFile(layout::CaCert(dir_), path);
  ASSERT_FALSE(v.ok());
  EXPECT_NE(v.status().message().find(path), std::string::npos);
}

TEST_F(PkiDirTest, MismatchedKeyIsNamed) {
  ASSERT_TRUE(IssueIdentity(dir_, "a", {Role::kWorker, 30}).ok());
  ASSERT_TRUE(IssueIdentity(dir_, "b", {Role::kWorker, 30}).ok());
  Status s = VerifyIdentity(layout::CaCert(dir_), layout::Crl(dir_), layout::Cert(dir_, "a"), layout::Key(dir_, "b"));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("does not belong"), std::string::npos) << s;
}

}  // namespace
}  // namespace btrl::pki
