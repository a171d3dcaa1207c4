// `btrl export`: writes a tree that stock BehaviorTree.CPP v4 loads with typed ports (see
// core/bt/export.h): learnable ports as blackboard entries a policy node fills in, or, with
// --theta, filled in with one context's learned values.
#include <cstdio>
#include <fstream>
#include <sstream>

#include "core/bt/export.h"
#include "services/cli/commands.h"
#include "services/cli/flags.h"
#include "workers/sim/obstacle2d_nodes.h"

namespace btrl::cli {

int ExportCommand(const std::vector<std::string>& args) {
  std::string tree_file, tree_id, theta_text, out_file;
  Flags f("export");
  f.String("tree", &tree_file, "the BT.CPP v4 XML file to export (required)");
  f.String("tree-id", &tree_id, "the BehaviorTree to export as main (default: the file's main tree)");
  f.String("theta", &theta_text,
           "fill the learnable ports with these values (1.dx,1.dz,2.dx,...); default: blackboard "
           "entries {theta_<i>_<port>} declared learnable in TreeNodesModel");
  f.String("out", &out_file, "where to write the exported XML (default: stdout)");
  if (auto exit_code = f.ParseCommandLine(args)) return *exit_code;
  if (tree_file.empty()) return Fail("export", "--tree is required", 2);
  std::ifstream in(tree_file, std::ios::binary);
  if (!in) return Fail("export", "cannot open " + tree_file, 2);
  std::stringstream text;
  text << in.rdbuf();
  bt::Factory factory;
  if (Status s = sim::RegisterObstacle2dNodes(factory); !s.ok()) return FailWith("export", s);
  bt::ExportOptions options;
  options.tree_id = tree_id;
  if (!theta_text.empty()) {
    auto theta = ParseDoubleList(theta_text, "--theta");
    if (!theta.ok()) return Fail("export", theta.status().message(), 2);
    options.theta = *theta;
  }
  auto xml = bt::ExportForBehaviorTreeCpp(text.str(), factory, tree_file, options);
  if (!xml.ok()) return FailWith("export", xml.status());
  if (out_file.empty()) {
    std::fputs(xml->c_str(), stdout);
    return 0;
  }
  std::ofstream out(out_file, std::ios::binary);
  out << *xml;
  if (!out) return Fail("export", "cannot write " + out_file, 1);
  return 0;
}

}  // namespace btrl::cli
