#include "services/train/bo_learner.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/common/logging.h"
#include "services/train/learner_state.h"

namespace btrl::train {
namespace {

bool AllFinite(std::span<const float> v) {
  for (float x : v) {
    if (!std::isfinite(x)) return false;
  }
  return true;
}

class FrozenBoPolicy final : public FrozenPolicy {
 public:
  explicit FrozenBoPolicy(BoGreedyTable table) : table_(std::move(table)) {}
  Status Act(std::span<const float> obs, std::span<float> action) override { return table_.Act(obs, action); }

 private:
  BoGreedyTable table_;
};

}  // namespace

StatusOr<BoLearnerOptions> BoLearnerOptionsFor(const TrainOptions& o, const RunSetup& setup) {
  BoLearnerOptions b;
  b.obs_dim = setup.obs_dim;
  const std::vector<std::string> names = setup.task->tree().parameter_space().ComponentNames();
  if (static_cast<int>(names.size()) != setup.action_dim) {
    return InternalError("bt-bo: the tree has " + std::to_string(names.size()) +
                         " learnable components but the actor takes " + std::to_string(setup.action_dim));
  }
  for (const std::string& n : names) b.dims.push_back({n, -1.0, 1.0});
  b.bo.initial_points = o.bo_initial_points;
  const int n = static_cast<int>(setup.plan.training.size());
  b.bo.budget = std::max(1, o.episodes / std::max(1, n));
  b.plan = setup.plan;
  b.observed_space = setup.task->observed_context_space();
  b.seed = setup.plan.seeds.init;
  b.replay_capacity = o.buffer_size;
  return b;
}

int BoGreedyTable::Nearest(std::span<const float> obs) const {
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < keys.size(); ++i) {
    if (keys[i].empty()) continue;
    double d = 0;
    for (size_t k = 0; k < obs.size(); ++k) {
      const double u = (static_cast<double>(obs[k]) - keys[i][k]) * scale[k];
      d += u * u;
    }
    if (d < best_d) {  // strict: ties keep the lower index
      best_d = d;
      best = static_cast<int>(i);
    }
  }
  return best;
}

Status BoGreedyTable::Act(std::span<const float> obs, std::span<float> action) const {
  if (obs.size() != scale.size() || static_cast<int>(action.size()) != action_dim) {
    return InvalidArgumentError("bt-bo greedy action: observation/action sizes " + std::to_string(obs.size()) +
                                "/" + std::to_string(action.size()) + ", the run takes " +
                                std::to_string(scale.size()) + "/" + std::to_string(action_dim));
  }
  const int c = Nearest(obs);
  for (int j = 0; j < action_dim; ++j) action[j] = c < 0 ? 0.0f : best[c][j];
  return Status::Ok();
}

BoLearner::BoLearner(BoLearnerOptions options)
    : options_(std::move(options)),
      table_(options_.obs_dim, static_cast<int>(options_.dims.size()), options_.replay_capacity,
             rl::RateLimiter::Sb3(0, /*gradient_steps=*/0)) {}

Rng BoLearner::ContextStream(int context) const { return Rng(options_.seed).Derive({"bt-bo", context}); }

StatusOr<std::unique_ptr<BoLearner>> BoLearner::Create(BoLearnerOptions options) {
  const int n = static_cast<int>(options.plan.training.size());
  if (n < 1) return InvalidArgumentError("bt-bo needs at least one training context");
  if (options.obs_dim < 1 || options.observed_space.size() != options.obs_dim) {
    return InvalidArgumentError("bt-bo: the observation has " + std::to_string(options.obs_dim) +
                                " values but the observed-context space " +
                                std::to_string(options.observed_space.size()));
  }
  if (options.replay_capacity < 1) return InvalidArgumentError("bt-bo: replay capacity must be >= 1");
  std::unique_ptr<BoLearner> l(new BoLearner(std::move(options)));
  const BoLearnerOptions& o = l->options_;
  for (int i = 0; i < n; ++i) {
    BTRL_ASSIGN_OR_RETURN(bo::BayesianOptimiser b, bo::BayesianOptimiser::Create(o.dims, o.bo, l->ContextStream(i)));
    l->optimisers_.push_back(std::move(b));
  }
  for (const tasks::ContextDim& d : o.observed_space.dims()) {
    if (!(d.hi > d.lo) || !std::isfinite(d.hi - d.lo)) {
      return InvalidArgumentError("bt-bo: observed context dimension " + d.name + " has no finite range");
    }
    l->greedy_.scale.push_back(1.0 / (d.hi - d.lo));
  }
  l->greedy_.keys.assign(n, {});
  l->greedy_.best.assign(n, {});
  l->greedy_.action_dim = l->action_dim();
  l->best_y_.assign(n, -std::numeric_limits<double>::infinity());
  return l;
}

Status BoLearner::Explore(int64_t episode, Rng& episode_rng, std::span<const float> obs,
                          std::span<float> action) {
  if (static_cast<int>(action.size()) != action_dim() || static_cast<int>(obs.size()) != obs_dim()) {
    return InvalidArgumentError("bt-bo: observation/action sizes " + std::to_string(obs.size()) + "/" +
                                std::to_string(action.size()) + ", the run takes " +
                                std::to_string(obs_dim()) + "/" + std::to_string(action_dim()));
  }
  if (episode < 0) return InvalidArgumentError("bt-bo: training episode " + std::to_string(episode) + " < 0");
  const int c = options_.plan.ContextIndexForEpisode(episode);
  auto x = optimisers_[c].Suggest();
  if (!x.ok()) {
    return InternalError("bt-bo, training context " + std::to_string(c) + ", episode " + std::to_string(episode) +
                         ": " + x.status().message());
  }
  for (int j = 0; j < action_dim(); ++j) action[j] = static_cast<float>((*x)[j]);
  return Status::Ok();
}

Status BoLearner::Greedy(std::span<const float> obs, std::span<float> action) { return greedy_.Act(obs, action); }

Status BoLearner::Insert(int64_t episode, const rollout::Transition& t) {
  const std::string where = "episode " + std::to_string(episode) + ", transition " + std::to_string(t.index);
  if (static_cast<int>(t.obs.size()) != obs_dim() || static_cast<int>(t.next_obs.size()) != obs_dim() ||
      static_cast<int>(t.action.size()) != action_dim()) {
    return InvalidArgumentError("bt-bo: " + where + " has obs/action/next_obs sizes " + std::to_string(t.obs.size()) +
                                "/" + std::to_string(t.action.size()) + "/" + std::to_string(t.next_obs.size()) +
                                ", the run takes " + std::to_string(obs_dim()) + "/" +
                                std::to_string(action_dim()));
  }
  const rl::TransitionKey key{episode, t.index};
  if (key <= table_.last_key()) {  // a duplicate: the table counts it and changes nothing
    return table_.Insert(key, t.obs, t.action, static_cast<float>(t.reward), t.next_obs, t.terminal);
  }
  if (episode < 0) return InvalidArgumentError("bt-bo: " + where + ": the episode is negative");
  if (t.index != 0) {
    return InvalidArgumentError("bt-bo learns from one transition per episode (the episode-based actor's); " +
                                where + " is not the first");
  }
  if (!AllFinite(t.obs) || !AllFinite(t.next_obs) || !std::isfinite(t.reward) ||
      !std::isfinite(static_cast<float>(t.reward))) {
    return InvalidArgumentError("bt-bo: " + where + " has a non-finite observation or reward");
  }
  const int c = options_.plan.ContextIndexForEpisode(episode);
  const std::vector<double> x(t.action.begin(), t.action.end());
  if (Status s = optimisers_[c].Observe(x, t.reward); !s.ok()) {
    return InvalidArgumentError("bt-bo, training context " + std::to_string(c) + ", " + where + ": " + s.message());
  }
  // Everything the table checks was checked above: a failure here is a bug.
  const Status s = table_.Insert(key, t.obs, t.action, static_cast<float>(t.reward), t.next_obs, t.terminal);
  BTRL_CHECK(s.ok()) << "bt-bo replay table refused a checked transition: " << s.ToString();
  if (greedy_.keys[c].empty()) greedy_.keys[c] = t.obs;
  if (t.reward > best_y_[c]) {  // strict: the first maximum, as BayesianOptimiser::Best()
    best_y_[c] = t.reward;
    greedy_.best[c] = t.action;
  }
  return Status::Ok();
}

StatusOr<std::unique_ptr<FrozenPolicy>> BoLearner::Freeze(int64_t version) {
  return std::unique_ptr<FrozenPolicy>(new FrozenBoPolicy(greedy_));
}

checkpoint::LearnerState BoLearner::Capture() const {
  checkpoint::LearnerState c;
  checkpoint::BoLearnerState* b = c.mutable_bo();
  b->set_action_dim(action_dim());
  for (int i = 0; i < num_contexts(); ++i) {
    const bo::BoCheckpoint k = optimisers_[i].Checkpoint();
    checkpoint::BoContextState* s = b->add_contexts();
    s->set_version(k.version);
    s->set_context_index(i);
    s->mutable_rng()->set_seed(k.rng_seed);
    for (uint64_t w : k.rng_state) s->mutable_rng()->add_words(w);
    s->set_dim(action_dim());
    for (const std::vector<double>& x : k.xs) {
      for (double v : x) s->add_xs(v);
    }
    for (double y : k.ys) s->add_ys(y);
    for (float v : greedy_.keys[i]) s->add_key_obs(v);
  }
  CaptureReplayTable(table_, &c);
  return c;
}

std::string BoLearner::ReplayRows(int64_t from, int64_t to) const {
  return SerializeReplayRows(table_.buffer(), from, to);
}

Status BoLearner::Restore(const checkpoint::LearnerState& c, std::string_view replay_rows) {
  if (!c.has_bo()) return DataLossError("the checkpoint is a SAC learner's; this run learns with bt-bo");
  const checkpoint::BoLearnerState& b = c.bo();
  const int n = num_contexts();
  if (b.action_dim() != action_dim() || b.contexts_size() != n) {
    return DataLossError("the bt-bo checkpoint has " + std::to_string(b.contexts_size()) + " contexts of " +
                         std::to_string(b.action_dim()) + " parameters, the run " + std::to_string(n) + " of " +
                         std::to_string(action_dim()));
  }
  // Everything is rebuilt aside first, so a bad checkpoint leaves this learner as it was.
  std::vector<bo::BayesianOptimiser> optimisers;
  BoGreedyTable greedy = greedy_;
  std::vector<double> best_y(n, -std::numeric_limits<double>::infinity());
  for (int i = 0; i < n; ++i) {
    const checkpoint::BoContextState& s = b.contexts(i);
    const std::string what = "bt-bo checkpoint, context " + std::to_string(i);
    const size_t dim = static_cast<size_t>(action_dim());
    if (s.context_index() != i || s.dim() != action_dim() ||
        static_cast<size_t>(s.xs_size()) != dim * static_cast<size_t>(s.ys_size())) {
      return DataLossError(what + ": malformed (index, dimension or point count)");
    }
    if (s.key_obs_size() != 0 && s.key_obs_size() != obs_dim()) return DataLossError(what + ": malformed key observation");
    if ((s.key_obs_size() == 0) != (s.ys_size() == 0)) {
      return DataLossError(what + ": a key observation goes with the first evaluation");
    }
    bo::BoCheckpoint k;
    k.version = s.version();
    Rng rng;
    BTRL_RETURN_IF_ERROR(LoadRng(s.rng(), &rng, what));
    if (rng.seed() != ContextStream(i).seed()) return DataLossError(what + ": its stream is not this run's");
    k.rng_seed = rng.seed();
    k.rng_state = rng.Save();
    for (int e = 0; e < s.ys_size(); ++e) {
      k.xs.emplace_back(s.xs().begin() + e * dim, s.xs().begin() + (e + 1) * dim);
      k.ys.push_back(s.ys(e));
    }
    auto restored = bo::BayesianOptimiser::Restore(options_.dims, options_.bo, k);
    if (!restored.ok()) return DataLossError(what + ": " + restored.status().message());
    optimisers.push_back(std::move(*restored));
    greedy.keys[i].assign(s.key_obs().begin(), s.key_obs().end());
    greedy.best[i].clear();
    for (size_t e = 0; e < k.ys.size(); ++e) {
      if (k.ys[e] > best_y[i]) {
        best_y[i] = k.ys[e];
        greedy.best[i].assign(k.xs[e].begin(), k.xs[e].end());
      }
    }
  }
  rl::ReplayTable table(obs_dim(), action_dim(), options_.replay_capacity, rl::RateLimiter::Sb3(0, 0));
  BTRL_RETURN_IF_ERROR(RestoreReplayTable(c, replay_rows, &table));
  optimisers_ = std::move(optimisers);
  greedy_ = std::move(greedy);
  best_y_ = std::move(best_y);
  table_ = std::move(table);
  return Status::Ok();
}

}  // namespace btrl::train
