#include "core/bt/tree.h"

#include <exception>
#include <fstream>
#include <sstream>

#include "core/bt/internal/builtin_nodes.h"
#include "core/bt/internal/compiled_tree.h"
#include "core/bt/internal/executor.h"
#include "core/bt/internal/tree_compiler.h"

namespace btrl::bt {

Tree::Tree(std::unique_ptr<const internal::CompiledTree> compiled)
    : compiled_(std::move(compiled)) {}

Tree::~Tree() = default;

StatusOr<std::shared_ptr<const Tree>> Tree::FromFile(const std::string& path, const Factory& f) {
  return FromFile(path, f, "");
}

StatusOr<std::shared_ptr<const Tree>> Tree::Create(const Factory& f, const std::string& tree_id) {
  if (f.documents().empty()) {
    return NotFoundError("Tree::Create(\"" + tree_id + "\"): the factory has no registered "
                         "BehaviorTree documents");
  }
  return FromText("", f, f.documents().front()->source, tree_id);
}

StatusOr<std::shared_ptr<const Tree>> Tree::FromFile(const std::string& path, const Factory& f,
                                                     const std::string& tree_id) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return NotFoundError("cannot open behavior tree file " + path);
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return DataLossError("cannot read behavior tree file " + path);
  return FromText(text.str(), f, path, tree_id);
}

StatusOr<std::shared_ptr<const Tree>> Tree::FromText(std::string_view xml, const Factory& f,
                                                     std::string source_name,
                                                     const std::string& tree_id) {
  try {
    internal::TreeCompiler compiler(f, std::move(source_name));
    BTRL_ASSIGN_OR_RETURN(std::unique_ptr<internal::CompiledTree> compiled,
                          compiler.Compile(xml, tree_id));
    return std::shared_ptr<const Tree>(new Tree(std::move(compiled)));
  } catch (const std::bad_alloc&) {
    return InternalError("out of memory while loading a behavior tree");
  } catch (const std::exception& e) {
    return InternalError(std::string("behavior tree loading failed: ") + e.what());
  }
}

const ParameterSpace& Tree::parameter_space() const { return compiled_->space; }
const std::string& Tree::source_name() const { return compiled_->source; }
const std::string& Tree::main_tree_id() const { return compiled_->main_tree; }
int Tree::node_count() const { return static_cast<int>(compiled_->nodes.size()); }

Tree::NodeInfo Tree::node(int index) const {
  const internal::CompiledNode& n = compiled_->nodes.at(static_cast<size_t>(index));
  return NodeInfo{n.id, n.name, n.path, n.line,
                  internal::CategoryName(internal::CategoryOf(n.kind))};
}

StatusOr<std::unique_ptr<TreeInstance>> Tree::Instantiate(const InstanceOptions& opts) const {
  try {
    BTRL_ASSIGN_OR_RETURN(std::unique_ptr<internal::Executor> executor,
                          internal::Executor::Create(shared_from_this(), opts));
    return std::unique_ptr<TreeInstance>(new TreeInstance(std::move(executor)));
  } catch (const std::bad_weak_ptr&) {
    return FailedPreconditionError("Tree::Instantiate needs a Tree owned by a std::shared_ptr");
  } catch (const std::exception& e) {
    return InternalError(std::string("behavior tree instantiation failed: ") + e.what());
  }
}

}  // namespace btrl::bt
