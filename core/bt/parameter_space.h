// ParameterSpace: the learnable parameters of a tree, one ParameterizedAction per Action Node with
// at least one port written `learn(lo, hi)` in the XML, numbered 1..n depth-first in pre-order over
// the fully expanded tree (SubTrees inlined). The policy's action vector maps onto these names
// ("1.dx", "1.dz", "2.dx", ...), never onto bare indices.
//
// Thread safety: immutable after construction; share freely.
#pragma once

#include <string>
#include <vector>

namespace btrl::bt {

// One learnable component: the port name and its bounds, lo < hi, both finite.
struct ParamComponent {
  std::string name;
  double lo = 0.0;
  double hi = 0.0;
};

struct ParameterizedAction {
  int index = 0;           // 1..n, depth-first pre-order over the expanded tree
  std::string node_id;     // registration ID, e.g. "MoveRelative"
  std::string node_name;   // XML `name`, else the ID
  std::string path;        // unique, e.g. "MainTree/ReactiveSequence/Sequence/MoveRelative[2]"
  int line = 0;            // XML line of the node
  std::vector<ParamComponent> components;  // in the node type's ProvidedPorts() order
};

class ParameterSpace {
 public:
  ParameterSpace() = default;
  // `actions` must be numbered 1..n in order.
  explicit ParameterSpace(std::vector<ParameterizedAction> actions);

  const std::vector<ParameterizedAction>& actions() const { return actions_; }
  // The action with the given 1-based index, or nullptr.
  const ParameterizedAction* Find(int index) const;

  int size() const { return static_cast<int>(actions_.size()); }  // n
  int max_components() const { return max_components_; }          // p = max_i m^i
  int total_components() const { return total_components_; }      // m = sum_i m^i
  // Offset of action `index`'s first component in the flat m-vector (episode-based policies).
  int offset(int index) const;

  // "<index>.<port>" for every component in order, e.g. {"1.dx", "1.dz", "2.dx", "2.dz"}.
  std::vector<std::string> ComponentNames() const;

 private:
  std::vector<ParameterizedAction> actions_;
  std::vector<int> offsets_;
  int max_components_ = 0;
  int total_components_ = 0;
};

}  // namespace btrl::bt
