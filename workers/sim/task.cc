#include "workers/sim/task.h"

#include "core/bt/factory.h"
#include "core/tasks/obstacle2d_rules.h"
#include "workers/sim/builtin_trees.h"
#include "workers/sim/flat_obstacle2d_env.h"
#include "workers/sim/obstacle2d_nodes.h"
#include "workers/sim/obstacle2d_world.h"

namespace btrl::sim {
namespace {

class Obstacle2dTask final : public rollout::Task {
 public:
  Obstacle2dTask(std::string name, std::shared_ptr<const bt::Tree> tree, std::string source)
      : name_(std::move(name)), tree_(std::move(tree)), source_(std::move(source)) {}

  const std::string& name() const override { return name_; }
  const tasks::ContextSpace& context_space() const override { return tasks::obstacle2d::Space(); }
  double reward_scale() const override { return tasks::obstacle2d::kRewardScale; }
  const bt::Tree& tree() const override { return *tree_; }
  const std::string& tree_source() const override { return source_; }
  std::unique_ptr<rollout::EpisodeWorld> NewWorld() const override {
    return std::make_unique<Obstacle2dWorld>();
  }
  StatusOr<std::unique_ptr<rollout::FlatEnv>> NewFlatEnv() const override {
    if (name_ != "obstacle2d") return rollout::Task::NewFlatEnv();  // SPEC.md §2.2 defines one
    return std::unique_ptr<rollout::FlatEnv>(new FlatObstacle2dEnv());
  }

 private:
  std::string name_;
  std::shared_ptr<const bt::Tree> tree_;
  std::string source_;
};

StatusOr<std::unique_ptr<rollout::Task>> MakeObstacle2d(const rollout::TaskOptions& options) {
  if (options.num_actions < 3 || options.num_actions > 6) {
    return InvalidArgumentError(options.name + " supports K = 3..6 parameterized motions, got " +
                                std::to_string(options.num_actions));
  }
  bt::Factory factory;
  BTRL_RETURN_IF_ERROR(RegisterObstacle2dNodes(factory));
  std::string source;
  StatusOr<std::shared_ptr<const bt::Tree>> tree = NotFoundError("");
  if (!options.tree_text.empty()) {
    source = options.tree_file.empty() ? "<tree text>" : options.tree_file;
    tree = bt::Tree::FromText(options.tree_text, factory, source, options.tree_id);
  } else if (!options.tree_file.empty()) {
    source = options.tree_file;
    tree = bt::Tree::FromFile(options.tree_file, factory, options.tree_id);
  } else {
    const std::string key = options.name + "_k" + std::to_string(options.num_actions);
    BTRL_ASSIGN_OR_RETURN(std::string xml, BuiltinTree(key));
    source = "deploy/trees/" + key + ".xml";
    tree = bt::Tree::FromText(xml, factory, source, options.tree_id);
  }
  if (!tree.ok()) return tree.status();
  return std::unique_ptr<rollout::Task>(new Obstacle2dTask(options.name, *tree, source));
}

}  // namespace

StatusOr<std::string> BuiltinTree(const std::string& name) {
  for (const BuiltinTreeText& t : BuiltinTrees()) {
    if (name == t.name) return std::string(t.xml);
  }
  return NotFoundError("no built-in tree named '" + name + "'");
}

void RegisterSimTasks(rollout::TaskRegistry& registry) {
  registry.Register("obstacle2d", MakeObstacle2d);
  registry.Register("obstacle2d-forbidden", MakeObstacle2d);
}

const rollout::TaskRegistry& SimTasks() {
  static const rollout::TaskRegistry* registry = [] {
    auto* r = new rollout::TaskRegistry();
    RegisterSimTasks(*r);
    return r;
  }();
  return *registry;
}

StatusOr<std::unique_ptr<rollout::Task>> MakeTask(const rollout::TaskOptions& options) {
  return SimTasks().Make(options);
}

}  // namespace btrl::sim
