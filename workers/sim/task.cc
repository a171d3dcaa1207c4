#include "workers/sim/task.h"

#include <functional>

#include "core/bt/factory.h"
#include "core/tasks/obstacle2d_rules.h"
#include "core/tasks/pivoting_rules.h"
#include "workers/sim/builtin_trees.h"
#include "workers/sim/flat_obstacle2d_env.h"
#include "workers/sim/obstacle2d_nodes.h"
#include "workers/sim/obstacle2d_world.h"
#include "workers/sim/pivoting_nodes.h"
#include "workers/sim/pivoting_world.h"

namespace btrl::sim {
namespace {

class Obstacle2dTask final : public rollout::Task {
 public:
  Obstacle2dTask(std::string name, std::shared_ptr<const bt::Tree> tree, std::string source,
                 bool flat_budget_observed, double flat_action_bound, bool bt_budget_observed)
      : name_(std::move(name)),
        tree_(std::move(tree)),
        source_(std::move(source)),
        flat_budget_observed_(flat_budget_observed),
        flat_action_bound_(flat_action_bound),
        bt_budget_observed_(bt_budget_observed) {}

  const std::string& name() const override { return name_; }
  const tasks::ContextSpace& context_space() const override { return tasks::obstacle2d::Space(); }
  double reward_scale() const override { return tasks::obstacle2d::kRewardScale; }
  const bt::Tree& tree() const override { return *tree_; }
  const std::string& tree_source() const override { return source_; }
  std::unique_ptr<rollout::EpisodeWorld> NewWorld() const override {
    return std::make_unique<Obstacle2dWorld>(bt_budget_observed_);
  }
  StatusOr<std::unique_ptr<rollout::FlatEnv>> NewFlatEnv() const override {
    if (name_ != "obstacle2d") return rollout::Task::NewFlatEnv();  // SPEC.md §2.2 defines one
    return std::unique_ptr<rollout::FlatEnv>(new FlatObstacle2dEnv(flat_budget_observed_, flat_action_bound_));
  }

 private:
  std::string name_;
  std::shared_ptr<const bt::Tree> tree_;
  std::string source_;
  bool flat_budget_observed_;
  double flat_action_bound_;
  bool bt_budget_observed_;
};

class PivotingTask final : public rollout::Task {
 public:
  PivotingTask(std::string name, std::shared_ptr<const bt::Tree> tree, std::string source,
               rollout::FixedContexts contexts,
               std::function<std::unique_ptr<rollout::EpisodeWorld>()> new_world)
      : name_(std::move(name)),
        tree_(std::move(tree)),
        source_(std::move(source)),
        contexts_(std::move(contexts)),
        new_world_(std::move(new_world)) {}

  const std::string& name() const override { return name_; }
  const tasks::ContextSpace& context_space() const override { return tasks::pivoting::SetupSpace(); }
  const tasks::ContextSpace& observed_context_space() const override {
    return tasks::pivoting::ObservedSpace();
  }
  std::optional<rollout::FixedContexts> fixed_contexts() const override { return contexts_; }
  double reward_scale() const override { return tasks::pivoting::kRewardScale; }
  const bt::Tree& tree() const override { return *tree_; }
  const std::string& tree_source() const override { return source_; }
  std::unique_ptr<rollout::EpisodeWorld> NewWorld() const override {
    if (new_world_) return new_world_();
    return std::make_unique<PivotingWorld>();
  }

 private:
  std::string name_;
  std::shared_ptr<const bt::Tree> tree_;
  std::string source_;
  rollout::FixedContexts contexts_;
  std::function<std::unique_ptr<rollout::EpisodeWorld>()> new_world_;
};

// The tree of `options` (options.tree_id of a multi-tree document): its text, its file, or the
// built-in `builtin` (deploy/trees/<builtin>.xml).
StatusOr<std::shared_ptr<const bt::Tree>> LoadTree(const rollout::TaskOptions& options,
                                                   const bt::Factory& factory,
                                                   const std::string& builtin, std::string* source) {
  if (!options.tree_text.empty()) {
    *source = options.tree_file.empty() ? "<tree text>" : options.tree_file;
    return bt::Tree::FromText(options.tree_text, factory, *source, options.tree_id);
  }
  if (!options.tree_file.empty()) {
    *source = options.tree_file;
    return bt::Tree::FromFile(options.tree_file, factory, options.tree_id);
  }
  BTRL_ASSIGN_OR_RETURN(std::string xml, BuiltinTree(builtin));
  *source = "deploy/trees/" + builtin + ".xml";
  return bt::Tree::FromText(xml, factory, *source, options.tree_id);
}

StatusOr<std::unique_ptr<rollout::Task>> MakeObstacle2d(const rollout::TaskOptions& options) {
  if (options.num_actions < 3 || options.num_actions > 6) {
    return InvalidArgumentError(options.name + " supports K = 3..6 parameterized motions, got " +
                                std::to_string(options.num_actions));
  }
  if (!options.training_set.empty()) {
    return InvalidArgumentError(options.name + " samples its training contexts; it has no named "
                                "training set ('" + options.training_set + "' given)");
  }
  bt::Factory factory;
  BTRL_RETURN_IF_ERROR(RegisterObstacle2dNodes(factory));
  std::string source;
  BTRL_ASSIGN_OR_RETURN(
      auto tree,
      LoadTree(options, factory, options.name + "_k" + std::to_string(options.num_actions), &source));
  if (options.flat_budget_observed && options.name != "obstacle2d") {
    return InvalidArgumentError("the flat time limit 'observed' is for obstacle2d's flat-SAC environment; " +
                                options.name + " has none");
  }
  const double bound = options.flat_action_bound.value_or(tasks::obstacle2d::kFlatMoveBound);
  if (!(bound > 0 && bound <= 0.5)) {
    return InvalidArgumentError("the flat action bound must be in (0, 0.5] m, got " + std::to_string(bound));
  }
  if (options.flat_action_bound.has_value() && options.name != "obstacle2d") {
    return InvalidArgumentError("a flat action bound is for obstacle2d's flat-SAC environment; " + options.name +
                                " has none");
  }
  return std::unique_ptr<rollout::Task>(new Obstacle2dTask(options.name, tree, source, options.flat_budget_observed,
                                                           bound, options.bt_budget_observed));
}

StatusOr<std::unique_ptr<rollout::Task>> MakePivotingWith(
    const rollout::TaskOptions& options, std::function<std::unique_ptr<rollout::EpisodeWorld>()> new_world) {
  if (options.num_actions != 3) {
    return InvalidArgumentError(options.name + " has K = 3 parameterized motions, got " +
                                std::to_string(options.num_actions));
  }
  if (options.bt_budget_observed || options.flat_budget_observed) {
    return InvalidArgumentError(options.name + " has no way-point budget to observe");
  }
  rollout::FixedContexts contexts;
  contexts.training_set = options.training_set.empty() ? "pi_i" : options.training_set;
  BTRL_ASSIGN_OR_RETURN(contexts.training, tasks::pivoting::TrainingContexts(contexts.training_set));
  contexts.validation = tasks::pivoting::AllBoxes();
  bt::Factory factory;
  BTRL_RETURN_IF_ERROR(RegisterPivotingNodes(factory));
  std::string source;
  BTRL_ASSIGN_OR_RETURN(auto tree, LoadTree(options, factory, "pivoting", &source));
  return std::unique_ptr<rollout::Task>(
      new PivotingTask(options.name, tree, source, std::move(contexts), std::move(new_world)));
}

StatusOr<std::unique_ptr<rollout::Task>> MakePivoting(const rollout::TaskOptions& options) {
  return MakePivotingWith(options, nullptr);
}

}  // namespace

const std::vector<std::string>& HardwareTaskNames() {
  static const std::vector<std::string> names = {"pivoting-hw"};
  return names;
}

bool IsHardwareTask(const std::string& name) {
  for (const std::string& n : HardwareTaskNames()) {
    if (n == name) return true;
  }
  return false;
}

StatusOr<std::unique_ptr<rollout::Task>> MakePivotingTask(
    const rollout::TaskOptions& options, std::function<std::unique_ptr<rollout::EpisodeWorld>()> new_world) {
  return MakePivotingWith(options, std::move(new_world));
}

StatusOr<std::string> BuiltinTree(const std::string& name) {
  for (const BuiltinTreeText& t : BuiltinTrees()) {
    if (name == t.name) return std::string(t.xml);
  }
  return NotFoundError("no built-in tree named '" + name + "'");
}

void RegisterSimTasks(rollout::TaskRegistry& registry) {
  registry.Register("obstacle2d", MakeObstacle2d);
  registry.Register("obstacle2d-forbidden", MakeObstacle2d);
  registry.Register("pivoting-sim", MakePivoting);
  registry.Register("pivoting-hw", MakePivoting);  // planned here; run by hardware workers only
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
