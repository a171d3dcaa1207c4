// Specs of the status-transition loggers: the StatusObserver hook (every transition, BT.CPP's
// order, halts included), TextLogger's lines, and BtlogLogger's FileLogger2 file read back byte by
// byte (header, tree XML with _uid, records).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <span>
#include <unistd.h>

#include "core/bt/btlog_logger.h"
#include "core/bt/parameter_source.h"
#include "core/bt/testing/extension_fakes.h"
#include "core/bt/testing/fake_nodes.h"
#include "core/bt/text_logger.h"
#include "core/bt/tree.h"

namespace btrl::bt {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using testing::F;
using testing::Harness;
using testing::R;
using testing::S;
constexpr NodeStatus I = NodeStatus::kIdle;

class Recorder : public StatusObserver {
 public:
  explicit Recorder(const Tree& tree) : tree_(tree) {}
  void OnStatusChange(const StatusChange& c) override {
    seen.push_back(tree_.node(c.uid - 1).name + ":" + NodeStatusName(c.previous) + "->" +
                   NodeStatusName(c.status));
  }
  std::vector<std::string> seen;

 private:
  const Tree& tree_;
};

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          (std::to_string(::getpid()) + "_" + name)).string();
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(StatusObserverTest, HearsEveryTransitionInBtCppOrder) {
  Harness h;
  auto tree = h.Make(R"(<Sequence name="Seq"><Sync name="A"/><Sync name="B"/></Sequence>)");
  Recorder rec(tree->tree());
  tree->SetStatusObserver(&rec);
  EXPECT_EQ(tree->Tick(), S);
  EXPECT_THAT(rec.seen, ElementsAre("Seq:IDLE->RUNNING", "A:IDLE->SUCCESS", "B:IDLE->SUCCESS",
                                    "A:SUCCESS->IDLE", "B:SUCCESS->IDLE", "Seq:RUNNING->SUCCESS",
                                    "Seq:SUCCESS->IDLE"));
}

TEST(StatusObserverTest, HearsHaltsAndStopsWhenDetached) {
  Harness h;
  h.host.Script("Act", {R});
  auto tree = h.Make(R"(<Sequence name="Seq"><Act name="Act"/></Sequence>)");
  Recorder rec(tree->tree());
  tree->SetStatusObserver(&rec);
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(tree->Tick(), R);  // no change: nothing reported
  tree->Halt();
  EXPECT_THAT(rec.seen, ElementsAre("Seq:IDLE->RUNNING", "Act:IDLE->RUNNING", "Act:RUNNING->IDLE",
                                    "Seq:RUNNING->IDLE"));
  tree->SetStatusObserver(nullptr);
  EXPECT_EQ(tree->Tick(), R);
  EXPECT_EQ(rec.seen.size(), 4u);
}

TEST(StatusObserverTest, ASkippedNodeIsNotReported) {
  Harness h;
  auto tree = h.Make(R"(<Sequence name="Seq"><Sync name="A" _skipIf="true"/><Sync name="B"/></Sequence>)");
  Recorder rec(tree->tree());
  tree->SetStatusObserver(&rec);
  EXPECT_EQ(tree->Tick(), S);
  for (const std::string& s : rec.seen) EXPECT_THAT(s, ::testing::Not(HasSubstr("A:")));
}

TEST(TextLoggerTest, WritesTimeNamePreviousAndNewStatus) {
  Harness h;
  h.host.Script("Act", {R, S});
  auto tree = h.Make(R"(<Sequence name="Seq"><Act name="Act"/></Sequence>)",
                     InstanceOptions{.clock = &h.clock});
  std::ostringstream out;
  TextLogger log(tree->tree(), out, /*clock_origin_micros=*/0);
  tree->SetStatusObserver(&log);
  EXPECT_EQ(tree->Tick(), R);
  h.clock.AdvanceMicros(250'000);
  EXPECT_EQ(tree->Tick(), S);
  const std::string pad(22, ' ');  // "Seq" padded to 25
  EXPECT_EQ(out.str(),
            "[0.000]: Seq" + pad + " IDLE -> RUNNING\n"
            "[0.000]: Act" + pad + " IDLE -> RUNNING\n"
            "[0.250]: Act" + pad + " RUNNING -> SUCCESS\n"
            "[0.250]: Act" + pad + " SUCCESS -> IDLE\n"
            "[0.250]: Seq" + pad + " RUNNING -> SUCCESS\n"
            "[0.250]: Seq" + pad + " SUCCESS -> IDLE\n");
  EXPECT_EQ(log.transitions(), 6);
}

constexpr char kTwoTrees[] = R"xml(<root BTCPP_format="4" main_tree_to_execute="MainTree">
  <BehaviorTree ID="MainTree">
    <Sequence name="Seq">
      <SubTree ID="Grasp" name="grasp"/>
      <Move name="M" dx="learn(-0.5, 0.5)" dz="{z}"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Grasp"><Act name="Close"/></BehaviorTree>
</root>)xml";

TEST(BtlogLoggerTest, WritesTheFileLogger2LayoutAndReadsBack) {
  Harness h;
  h.host.Script("Close", {R, S});
  auto tree = Tree::FromText(kTwoTrees, h.factory, "two.xml");
  ASSERT_TRUE(tree.ok()) << tree.status();
  testing::ScriptHost& host = h.host;
  struct Fixed : ParameterSource {
    Status SelectParameters(const ParameterizedAction&, std::span<double> theta) override {
      theta[0] = 0.25;
      return Status::Ok();
    }
  } params;
  auto inst = (*tree)->Instantiate({.host = &host, .params = &params, .clock = &h.clock});
  ASSERT_TRUE(inst.ok()) << inst.status();
  ASSERT_TRUE((*inst)->blackboard().Set<double>("z", 0.0).ok());
  const std::string path = TempPath("episode.btlog");
  h.clock.SetMicros(5'000'000);
  auto log = BtlogLogger::Open(path, **tree,
                               {.start_unix_micros = 1'700'000'000'000'000,
                                .clock_origin_micros = 5'000'000});
  ASSERT_TRUE(log.ok()) << log.status();
  (*inst)->SetStatusObserver(log->get());
  EXPECT_EQ((*inst)->Tick(), R);
  h.clock.AdvanceMicros(1'500);
  EXPECT_EQ((*inst)->Tick(), S);
  ASSERT_TRUE((*log)->Close().ok());

  const std::string bytes = ReadAll(path);
  std::remove(path.c_str());
  ASSERT_GT(bytes.size(), 23u);
  EXPECT_EQ(bytes.substr(0, 18), "BTCPP4-FileLogger2");
  EXPECT_EQ(bytes[18], 1);  // protocol
  auto parsed = ParseBtlog(bytes);
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  EXPECT_EQ(parsed->protocol, 1);
  EXPECT_EQ(parsed->start_unix_micros, 1'700'000'000'000'000);
  EXPECT_EQ(static_cast<int64_t>(parsed->transitions.size()), (*log)->transitions());

  // The tree description: main tree and the SubTree instance, every node with its uid.
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(parsed->xml.c_str()), tinyxml2::XML_SUCCESS) << parsed->xml;
  const tinyxml2::XMLElement* root = doc.FirstChildElement("root");
  ASSERT_NE(root, nullptr);
  const tinyxml2::XMLElement* main = root->FirstChildElement("BehaviorTree");
  ASSERT_NE(main, nullptr);
  EXPECT_STREQ(main->Attribute("ID"), "MainTree");
  const tinyxml2::XMLElement* seq = main->FirstChildElement("Sequence");
  ASSERT_NE(seq, nullptr);
  EXPECT_EQ(seq->IntAttribute("_uid"), 1);
  const tinyxml2::XMLElement* sub = seq->FirstChildElement("SubTree");
  ASSERT_NE(sub, nullptr);
  EXPECT_STREQ(sub->Attribute("ID"), "Grasp");
  EXPECT_EQ(sub->IntAttribute("_uid"), 2);
  EXPECT_EQ(sub->FirstChildElement(), nullptr);
  const tinyxml2::XMLElement* move = seq->FirstChildElement("Move");
  ASSERT_NE(move, nullptr);
  EXPECT_EQ(move->IntAttribute("_uid"), 4);
  EXPECT_STREQ(move->Attribute("dx"), "learn(-0.5, 0.5)");
  EXPECT_STREQ(move->Attribute("dz"), "{z}");
  const tinyxml2::XMLElement* grasp = main->NextSiblingElement("BehaviorTree");
  ASSERT_NE(grasp, nullptr);
  EXPECT_STREQ(grasp->Attribute("ID"), "Grasp");
  EXPECT_STREQ(grasp->Attribute("_fullpath"), sub->Attribute("_fullpath"));
  const tinyxml2::XMLElement* close = grasp->FirstChildElement("Act");
  ASSERT_NE(close, nullptr);
  EXPECT_EQ(close->IntAttribute("_uid"), 3);
  EXPECT_STREQ(close->Attribute("name"), "Close");
  const tinyxml2::XMLElement* models = root->FirstChildElement("TreeNodesModel");
  ASSERT_NE(models, nullptr);
  EXPECT_THAT(parsed->xml, HasSubstr("<Action ID=\"Move\">"));

  // The records: uid, status and time since the origin, in order.
  std::vector<std::string> records;
  for (const Btlog::Transition& t : parsed->transitions) {
    records.push_back(std::to_string(t.micros) + ":" + std::to_string(t.uid) + ":" +
                      NodeStatusName(t.status));
  }
  EXPECT_THAT(records, ElementsAre("0:1:RUNNING", "0:2:RUNNING", "0:3:RUNNING",  // tick 1
                                   "1500:3:SUCCESS", "1500:3:IDLE", "1500:2:SUCCESS",
                                   "1500:4:SUCCESS",  // Move succeeds in OnStart
                                   "1500:2:IDLE", "1500:4:IDLE", "1500:1:SUCCESS",
                                   "1500:1:IDLE"));
}

// BT.CPP's FileLogger2 embeds the tree with each port's remapping string as written, so an enum
// port given by name shows the name; a port left to its default shows the default's text (BT.CPP's
// toStr of an enum is its number, as btrl's).
TEST(BtlogLoggerTest, TheTreeXmlShowsAnEnumPortByTheNameWritten) {
  Harness h;
  ASSERT_TRUE(testing::RegisterExtensionFakes(h.factory).ok());
  auto tree = Tree::FromText(R"(<root BTCPP_format="4">
  <BehaviorTree ID="Main">
    <Sequence>
      <GoToPose name="slow" goal="1,2" mode="SLOW"/>
      <GoToPose name="dflt" goal="3,4"/>
    </Sequence>
  </BehaviorTree>
</root>)", h.factory, "enum.xml");
  ASSERT_TRUE(tree.ok()) << tree.status();
  const std::string path = TempPath("enum.btlog");
  auto log = BtlogLogger::Open(path, **tree, {});
  ASSERT_TRUE(log.ok()) << log.status();
  ASSERT_TRUE((*log)->Close().ok());
  auto parsed = ParseBtlog(ReadAll(path));
  std::remove(path.c_str());
  ASSERT_TRUE(parsed.ok()) << parsed.status();
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(parsed->xml.c_str()), tinyxml2::XML_SUCCESS) << parsed->xml;
  std::map<std::string, std::string> mode;
  std::vector<const tinyxml2::XMLElement*> todo = {doc.RootElement()};
  while (!todo.empty()) {
    const tinyxml2::XMLElement* e = todo.back();
    todo.pop_back();
    if (std::string_view(e->Name()) == "GoToPose") mode[e->Attribute("name")] = e->Attribute("mode");
    for (auto* c = e->FirstChildElement(); c != nullptr; c = c->NextSiblingElement()) todo.push_back(c);
  }
  EXPECT_EQ(mode["slow"], "SLOW") << parsed->xml;
  EXPECT_EQ(mode["dflt"], "1") << parsed->xml;
}

TEST(BtlogLoggerTest, RefusesAnotherExtensionAndAnUnwritablePath) {
  Harness h;
  auto tree = h.Make(R"(<Sync name="A"/>)");
  auto txt = BtlogLogger::Open(TempPath("x.txt"), tree->tree());
  ASSERT_FALSE(txt.ok());
  EXPECT_THAT(txt.status().message(), HasSubstr("must end in .btlog"));
  auto missing = BtlogLogger::Open("/nonexistent-dir/x.btlog", tree->tree());
  ASSERT_FALSE(missing.ok());
  EXPECT_THAT(missing.status().message(), HasSubstr("cannot create btlog file /nonexistent-dir"));
}

TEST(BtlogParseTest, RejectsBadMagicTruncationAndPartialRecords) {
  EXPECT_THAT(ParseBtlog("hello").status().message(), HasSubstr("magic"));
  std::string ok = std::string("BTCPP4-FileLogger2") + '\1';
  ok += std::string("\3\0\0\0", 4) + "<a/>";  // N = 3 but 4 bytes follow: XML is "<a/"
  ok.pop_back();
  ok += std::string(8, '\0');
  ASSERT_TRUE(ParseBtlog(ok).ok()) << ParseBtlog(ok).status();
  EXPECT_EQ(ParseBtlog(ok)->xml, "<a/");
  EXPECT_THAT(ParseBtlog(ok + "abc").status().message(), HasSubstr("a partial record"));
  std::string bad_status = ok + std::string(8, '\0') + '\x07';
  EXPECT_THAT(ParseBtlog(bad_status).status().message(), HasSubstr("status 7"));
  EXPECT_THAT(ParseBtlog(ok.substr(0, 25)).status().message(), HasSubstr("truncated"));
}

}  // namespace
}  // namespace btrl::bt
