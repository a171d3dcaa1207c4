// CompiledTree: the immutable result of parsing a BT.CPP XML document: every node of the fully
// expanded tree (SubTrees inlined) in pre-order, each port bound to a literal, a learnable slot or
// a blackboard slot, and the ParameterSpace. The parser builds it; Tree owns it; each
// TreeInstance's Executor reads it. Internal to btrl_bt.
//
// Thread safety: immutable after the parser returns it.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/bt/factory.h"
#include "core/bt/parameter_space.h"
#include "core/bt/port.h"

namespace btrl::bt::internal {

enum class NodeKind : uint8_t {
  // Leaves.
  kCondition,
  kSyncAction,
  kStatefulAction,
  kAlwaysSuccess,
  kAlwaysFailure,
  // Control nodes (one or more children).
  kSequence,
  kSequenceWithMemory,
  kReactiveSequence,
  kFallback,
  kReactiveFallback,
  kParallel,
  // Decorators (exactly one child). kSubTree is the inlined SubTree's wrapper, as in BT.CPP.
  kInverter,
  kForceSuccess,
  kForceFailure,
  kRetryUntilSuccessful,
  kRepeat,
  kKeepRunningUntilFailure,
  kTimeout,
  kDelay,
  kSubTree,
};

enum class NodeCategory : uint8_t { kCondition, kAction, kControl, kDecorator };

NodeCategory CategoryOf(NodeKind kind);
// "Condition", "Action", "Control", "Decorator" (the TreeNodesModel / generic tag names).
const char* CategoryName(NodeCategory category);
// "a Condition", "an Action", "a Control", "a Decorator".
std::string CategoryWithArticle(NodeCategory category);

struct PortBinding {
  enum class Kind : uint8_t { kUnconnected, kLiteral, kLearnable, kBlackboard };
  Kind kind = Kind::kUnconnected;
  int index = -1;   // into CompiledTree::literals, the instance's learnable values, or slots
  std::string key;  // kBlackboard: the key as written in the XML (for messages)
};

struct CompiledNode {
  NodeKind kind = NodeKind::kSequence;
  std::string id;    // registration ID ("MoveRelative", "Sequence", "SubTree")
  std::string name;  // XML name, else the ID (for a SubTree: else the subtree's ID)
  std::string path;  // unique path in the expanded tree
  int line = 0;
  const PortList* ports = nullptr;             // the declared ports (never null)
  std::shared_ptr<const NodeManifest> manifest;  // registered leaves only
  std::vector<PortBinding> bindings;           // parallel to *ports
  std::vector<int32_t> children;               // node indices
  int an_index = 0;       // 1..n for a parameterized action
  int learn_offset = -1;  // first learnable slot of a parameterized action
};

// A blackboard entry of the expanded tree. Every port that uses it agrees on its type.
struct SlotDef {
  std::string key;
  PortType type = PortType::kString;
  bool typed = false;                // false until a port (or the caller) fixes the type
  std::optional<PortValue> initial;  // a SubTree literal remapping: set at instantiation
};

struct CompiledTree {
  std::string source;     // file name or "<string>", for messages
  std::string main_tree;  // ID of the BehaviorTree executed
  std::vector<CompiledNode> nodes;  // pre-order; the root is nodes[0]
  std::vector<PortValue> literals;
  std::vector<SlotDef> slots;
  std::vector<std::pair<std::string, int>> root_keys;  // root blackboard key -> slot, sorted
  std::vector<double> learn_initial;                   // midpoints of the learnable ranges
  ParameterSpace space;

  // "source:line: " for messages about a node.
  std::string Where(int line) const { return source + ":" + std::to_string(line) + ": "; }
};

}  // namespace btrl::bt::internal
