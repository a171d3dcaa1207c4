// ExportForBehaviorTreeCpp: rewrites a btrl tree document into one stock BehaviorTree.CPP v4
// loads with typed ports, for a robot team that runs BT.CPP instead of btrl.
//
//   - With no theta, every `learn(lo, hi)` port value becomes a blackboard entry
//     `{theta_<i>_<port>}` (i: the parameterized action's index, as in the parameter space) and
//     the entry is declared learnable in the tree's TreeNodesModel model
//     (`<SubTree ID="..."><input_port name="theta_1_dx" type="double">learn(-0.5, 0.5)`), which
//     BT.CPP reads as a port description and btrl reads back with the same parameter space. The
//     robot's policy node writes the entries before each action starts.
//   - With theta (one value per component, in ParameterSpace::ComponentNames() order, clamped to
//     the bounds), every `learn(lo, hi)` becomes that literal: the tree for one context.
//
// Fails with InvalidArgument when the document does not load in btrl, uses <include> (export
// the included file on its own), has a theta of the wrong size, or uses a SubTree that holds
// learnable ports more than once (its ports would need several values). The result is checked
// by loading it back (the parameter space must be unchanged in entry mode).
//
// Thread safety: a pure function; the Factory is only read.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/bt/factory.h"
#include "core/common/status.h"

namespace btrl::bt {

struct ExportOptions {
  // Empty: blackboard entries. Otherwise the value of every component.
  std::vector<double> theta;
  // The tree to export as main ("" : the document's main tree).
  std::string tree_id;
};

StatusOr<std::string> ExportForBehaviorTreeCpp(std::string_view xml, const Factory& factory,
                                               const std::string& source_name,
                                               const ExportOptions& options = {});

}  // namespace btrl::bt
