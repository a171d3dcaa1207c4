// The trees under deploy/trees/, compiled into the binary (generated at configure time by
// cmake/embed_trees.cmake) so `btrl` needs no data files at run time.
#pragma once

#include <span>

namespace btrl::sim {

struct BuiltinTreeText {
  const char* name;  // file name without .xml, e.g. "obstacle2d_k3"
  const char* xml;
};

std::span<const BuiltinTreeText> BuiltinTrees();

}  // namespace btrl::sim
