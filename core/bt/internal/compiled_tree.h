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
#include "core/bt/internal/script.h"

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
  // BT.CPP v4 built-ins added for parity (see builtin_nodes.cc for their ports).
  kScript,           // action: runs `code`
  kSetBlackboard,    // action
  kUnsetBlackboard,  // action
  kSleep,            // action (stateful)
  kScriptCondition,  // condition
  kWasEntryUpdated,  // condition
  kAsyncSequence,    // controls
  kAsyncFallback,
  kParallelAll,
  kIfThenElse,
  kWhileDoElse,
  kTryCatch,
  kSwitch,
  kRunOnce,          // decorators
  kPrecondition,
  kLoop,
  kSkipUnlessUpdated,
  kWaitValueUpdate,
  // Registered ControlNode / DecoratorNode types (parent_node.h).
  kUserControl,
  kUserDecorator,
  // Not a node type: the executor dispatches a node that has scripted pre/post conditions
  // through this kind (RtNode::dispatch), so nodes without them pay nothing for the feature.
  kConditioned,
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
  // As written in the XML: kBlackboard: the key (for messages); kLiteral: the value's text (so
  // loggers show an enum port's "RED" as BT.CPP's do, not 0); "" for a port's default value.
  std::string key;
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
  int16_t doc = 0;        // index into CompiledTree::sources (the file the node is written in)
  int32_t script = -1;      // Script, ScriptCondition, Precondition: CompiledTree::scripts index
  int32_t conditions = -1;  // _failureIf ... _post: CompiledTree::conditions index, -1: none
  int32_t param = 0;        // a literal built-in argument (RunOnce then_skip, Precondition else,
                            // Loop if_empty, TryCatch catch_on_halt: 0/1 or a NodeStatus)
  // Built-ins that name blackboard entries: the entries' slots, -1 for "a literal in texts".
  //   SetBlackboard {output, value}, UnsetBlackboard {key}, *Updated {entry}, Loop {queue, value},
  //   Switch {variable, case_1, ...}
  std::vector<int32_t> slots;
  std::vector<std::string> texts;  // literals parallel to slots
  std::vector<PortValue> values;   // SetBlackboard: the literal converted to the entry's type;
                                   // Loop: the literal queue's items
  PortType value_type = PortType::kString;  // Loop: the item type (LoopInt: int, ...)
  std::string subtree_id;  // kSubTree: the BehaviorTree ID it expands
};

// The scripted pre/post conditions of one node (indices into CompiledTree::scripts, -1: none),
// in BT.CPP's evaluation order.
struct NodeConditions {
  enum Pre { kFailureIf, kSuccessIf, kSkipIf, kWhile, kNumPre };
  enum Post { kOnSuccess, kOnFailure, kOnHalted, kPost, kNumPost };
  int32_t pre[kNumPre] = {-1, -1, -1, -1};
  int32_t post[kNumPost] = {-1, -1, -1, -1};
};

// A blackboard entry of the expanded tree. Every port that uses it agrees on its type.
struct SlotDef {
  std::string key;
  PortType type = PortType::kString;
  const CustomType* custom = nullptr;  // type == kCustom: which C++ type
  bool typed = false;                // false until a port (or the caller) fixes the type
  std::optional<PortValue> initial;  // a SubTree literal remapping: set at instantiation
  bool declared = false;             // a port or a script's := names it: `=` may assign it
  bool port_typed = false;           // a port fixed its type (else the entry is dynamic)
};

struct CompiledTree {
  std::string source;     // file name or "<string>", for messages
  std::vector<std::string> sources;  // every document read (main, includes, registered)
  int compile_doc = 0;               // while compiling: the document being expanded
  std::string main_tree;  // ID of the BehaviorTree executed
  std::vector<CompiledNode> nodes;  // pre-order; the root is nodes[0]
  std::vector<PortValue> literals;
  std::vector<SlotDef> slots;
  std::vector<std::pair<std::string, int>> root_keys;  // root blackboard key -> slot, sorted
  std::vector<double> learn_initial;                   // midpoints of the learnable ranges
  ParameterSpace space;
  std::vector<Script> scripts;
  std::vector<NodeConditions> conditions;
  EnumTable enums;  // the factory's scripting enums (enum ports, Switch cases by name)

  // "source:line: " for messages while compiling (the document being expanded).
  std::string Where(int line) const {
    return (sources.empty() ? source : sources[compile_doc]) + ":" + std::to_string(line) + ": ";
  }
  // "source:line: " for messages about a compiled node.
  std::string Where(const CompiledNode& n) const {
    return (sources.empty() ? source : sources[n.doc]) + ":" + std::to_string(n.line) + ": ";
  }
};

}  // namespace btrl::bt::internal
