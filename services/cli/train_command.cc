// `btrl train`: one run in one process, printing the learning curve and the validation evaluation.
//
// stdout carries results only (text or JSON lines), so the same command and seed give
// byte-identical output; progress, speed and wall time go to stderr.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/common/logging.h"
#include "scheduler/records/sweep_records.h"
#include "services/cli/commands.h"
#include "services/cli/flags.h"
#include "core/rl/sac_learner.h"
#include "services/config/sweep_config.h"
#include "services/runner/recorded_run.h"
#include "services/train/bo_learner.h"
#include "services/train/run_options.h"
#include "services/train/trainer.h"
#include "services/train/trainer_checkpoint.h"
#include "storage/result_reader.h"
#include "storage/result_store.h"

namespace btrl::cli {
namespace {

using train::CurvePoint;
using train::Evaluation;

std::string Num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.6f", v);
  return buf;
}

// Prints results as they come, in text or JSON lines, and progress on stderr.
class Printer : public train::TrainerObserver {
 public:
  // first_episode: episodes already done (a resumed run), for the speed figures.
  Printer(bool jsonl, int total_episodes, int progress_every, int first_episode)
      : jsonl_(jsonl), total_(total_episodes), progress_every_(progress_every),
        first_(first_episode), start_(std::chrono::steady_clock::now()) {}

  void OnEpisode(const train::EpisodeRecord& e) override {
    if (progress_every_ <= 0 || (e.episode + 1) % progress_every_ != 0) return;
    const double secs = Elapsed();
    std::fprintf(stderr,
                 "[%5d/%d] %.1f episodes/s  transitions %lld  gradient steps %lld  last curve %s  "
                 "%.1f s\n",
                 e.episode + 1, total_, (e.episode + 1 - first_) / secs, static_cast<long long>(e.env_steps),
                 static_cast<long long>(e.gradient_steps),
                 last_curve_.empty() ? "-" : last_curve_.c_str(), secs);
  }

  void OnCurvePoint(const CurvePoint& p) override {
    last_curve_ = Num(p.mean_return);
    if (jsonl_) {
      std::printf("{\"type\":\"curve\",\"episode\":%d,\"mean_return\":%s,\"collisions\":%d,"
                  "\"successes\":%d}\n",
                  p.episode, Num(p.mean_return).c_str(), p.collisions, p.successes);
    } else {
      std::printf("curve episode=%d mean_return=%s collisions=%d successes=%d\n", p.episode,
                  Num(p.mean_return).c_str(), p.collisions, p.successes);
    }
    std::fflush(stdout);
  }

  void PrintEvaluation(const rollout::Task& task, const Evaluation& e) {
    const auto& dims = task.context_space().dims();
    for (const train::ContextResult& c : e.contexts) {
      if (jsonl_) {
        std::string fields;
        for (size_t k = 0; k < dims.size(); ++k) {
          fields += ",\"" + dims[k].name + "\":" + Num(c.context[k]);
        }
        std::printf("{\"type\":\"eval\",\"context\":%d%s,"
                    "\"return\":%s,\"outcome\":\"%s\",\"steps\":%d}\n",
                    c.index, fields.c_str(), Num(c.episode_return).c_str(),
                    std::string(tasks::OutcomeName(c.outcome)).c_str(), c.steps);
      } else {
        std::printf("eval context=%d %s return=%s outcome=%s steps=%d\n", c.index,
                    tasks::FormatContext(task.context_space(), c.context).c_str(),
                    Num(c.episode_return).c_str(), std::string(tasks::OutcomeName(c.outcome)).c_str(),
                    c.steps);
      }
    }
  }

  void PrintSummary(const Evaluation& e, const std::vector<CurvePoint>& curve) {
    const auto conv = train::ConvergenceEpisode(curve);
    const std::string conv_text = conv ? std::to_string(*conv) : (jsonl_ ? "null" : "none");
    const double final_curve = curve.empty() ? 0 : curve.back().mean_return;
    if (jsonl_) {
      std::printf("{\"type\":\"summary\",\"validation_mean_return\":%s,\"validation_collisions\":%d,"
                  "\"validation_successes\":%d,\"validation_contexts\":%zu,\"final_curve\":%s,"
                  "\"convergence_episode\":%s}\n",
                  Num(e.mean_return).c_str(), e.collisions, e.successes, e.contexts.size(),
                  Num(final_curve).c_str(), conv_text.c_str());
    } else {
      std::printf("summary validation_mean_return=%s validation_collisions=%d/%zu "
                  "validation_successes=%d final_curve=%s convergence_episode=%s\n",
                  Num(e.mean_return).c_str(), e.collisions, e.contexts.size(), e.successes,
                  Num(final_curve).c_str(), conv_text.c_str());
    }
    std::fflush(stdout);
  }

  double Elapsed() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  bool jsonl_;
  int total_, progress_every_, first_;
  std::chrono::steady_clock::time_point start_;
  std::string last_curve_;
};

Status WriteCsvs(const std::string& dir, const train::Trainer& t, const Evaluation& e) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return InvalidArgumentError("--out " + dir + ": " + ec.message());
  std::ofstream curve(dir + "/curve.csv");
  curve << "episode,mean_return,collisions,successes\n";
  for (const CurvePoint& p : t.curve()) {
    curve << p.episode << "," << Num(p.mean_return) << "," << p.collisions << "," << p.successes << "\n";
  }
  std::ofstream eval(dir + "/evaluation.csv");
  eval << "context";
  for (const tasks::ContextDim& d : t.task().context_space().dims()) eval << "," << d.name;
  eval << ",return,outcome,steps\n";
  for (const train::ContextResult& c : e.contexts) {
    eval << c.index;
    for (double v : c.context) eval << "," << Num(v);
    eval << "," << Num(c.episode_return) << "," << tasks::OutcomeName(c.outcome) << "," << c.steps << "\n";
  }
  if (!curve || !eval) return InternalError("could not write the CSV files in " + dir);
  return Status::Ok();
}

// The unfinished runs of `db` trained with exactly these options (same key, seed and
// fingerprint; the episode count may differ), newest first.
StatusOr<std::vector<int64_t>> MatchingUnfinishedRuns(const std::string& db, const train::TrainOptions& o) {
  std::vector<int64_t> out;
  if (!std::filesystem::exists(db)) return out;
  BTRL_ASSIGN_OR_RETURN(auto reader, storage::ResultReader::Open(db));
  storage::RunFilter f;
  f.task = o.task.name;
  f.method = o.method;
  f.num_contexts = o.num_contexts;
  f.num_actions = o.task.num_actions;
  BTRL_ASSIGN_OR_RETURN(auto runs, reader->Runs(f));
  BTRL_ASSIGN_OR_RETURN(auto sweeps, reader->Sweeps());
  const std::string want = train::OptionsFingerprint(o);  // services/train/run_options.h
  for (auto it = runs.rbegin(); it != runs.rend(); ++it) {
    if (it->status == "finished" || it->record.seed != o.seed) continue;
    for (const storage::SweepInfo& sw : sweeps) {
      if (sw.id != it->record.sweep_id) continue;
      auto cfg = config::SweepConfigFromText(sw.config_text, "sweep " + std::to_string(sw.id));
      if (!cfg.ok()) break;
      config::RunSpec spec{it->record.task, it->record.method, it->record.num_contexts,
                           it->record.num_actions, it->record.seed_index, it->record.seed};
      auto theirs = train::TrainOptionsFor(cfg->config, spec);
      if (theirs.ok() && train::OptionsFingerprint(*theirs) == want) out.push_back(it->id);
      break;
    }
  }
  return out;
}

// bt-bo: per training context, what its optimiser found — the best theta (in task units, as the
// tree's ports get it) and the best of its initial Latin-hypercube points, for comparison.
void PrintBoContexts(const train::Trainer& t, const train::BoLearner& bo, bool jsonl) {
  const bt::ParameterSpace& space = t.task().tree().parameter_space();
  std::vector<const bt::ParamComponent*> components;
  for (const bt::ParameterizedAction& an : space.actions()) {
    for (const bt::ParamComponent& pc : an.components) components.push_back(&pc);
  }
  const std::vector<std::string> names = space.ComponentNames();
  for (int i = 0; i < bo.num_contexts(); ++i) {
    auto best = bo.optimiser(i).Best();
    if (!best.ok()) continue;
    const int initial = std::min<int>(bo.optimiser(i).options().initial_points, best->ys.size());
    const double initial_best = *std::max_element(best->ys.begin(), best->ys.begin() + initial);
    std::string theta;
    for (size_t j = 0; j < best->best_x.size(); ++j) {
      const double v = rollout::Unscale(static_cast<float>(best->best_x[j]), components[j]->lo, components[j]->hi);
      theta += jsonl ? (j ? "," : "") + std::string("\"") + names[j] + "\":" + Num(v) : " " + names[j] + "=" + Num(v);
    }
    if (jsonl) {
      std::printf("{\"type\":\"bo_context\",\"context\":%d,\"evaluations\":%zu,\"best_return\":%s,"
                  "\"best_evaluation\":%d,\"best_initial_return\":%s,\"theta\":{%s}}\n",
                  i, best->ys.size(), Num(best->best_y).c_str(), best->best_evaluation, Num(initial_best).c_str(),
                  theta.c_str());
    } else {
      std::printf("bo_context context=%d evaluations=%zu best_return=%s best_evaluation=%d best_initial_return=%s%s\n",
                  i, best->ys.size(), Num(best->best_y).c_str(), best->best_evaluation, Num(initial_best).c_str(),
                  theta.c_str());
    }
  }
}

}  // namespace

int TrainCommand(const std::vector<std::string>& args) {
  train::TrainOptions o;
  std::string method = "bt-sac", format = "text", out_dir, hidden = "256,256", context_order = "uniform";
  std::string flat_time_limit = config::kFlatTimeLimitBootstrap;
  double flat_action_bound = 0.05;  // SPEC.md §2.2's; set only when given
  int progress = 100, checkpoint_every = 100;
  std::string db;
  int64_t run_id = 0;
  bool resume = false;
  Flags f("train");
  f.String("task", &o.task.name, "task: obstacle2d | obstacle2d-forbidden | pivoting-sim");
  f.String("training-set", &o.task.training_set,
           "pivoting-sim: the named box set to train on (pi_i, pi_es, pi_el; default pi_i); obstacle2d: "
           "'validation' trains on the validation contexts (--contexts must equal --validation)");
  f.String("method", &method, "bt-sac (step-based, the paper's) | bt-sac-episode | sac (flat) | bt-bo "
           "(Bayesian optimisation per context)");
  f.Int("contexts", &o.num_contexts, "number of training contexts (Latin hypercube)");
  f.String("context-order", &context_order, "uniform (each episode draws its context) | cycle (in turn)");
  f.Int64("seed", &o.seed, "seed index; every random stream of the run derives from it");
  f.Int("episodes", &o.episodes, "training episodes (bt-bo: default 200 per context, a multiple of --contexts)");
  f.Int("K", &o.task.num_actions, "parameterized MoveRelative actions in the tree (3..6)");
  f.String("tree", &o.task.tree_file, "a BT.CPP v4 XML file to use instead of the built-in tree");
  f.Int("eval-every", &o.eval_every, "training episodes between learning-curve points (0: none)");
  f.Int("validation", &o.num_validation, "validation contexts");
  f.Double("reward-scale", &o.reward_scale, "SAC reward scale (0: the task's, 0.01 for obstacle2d)");
  f.Double("lr", &o.learning_rate, "learning rate of actor, critics and entropy coefficient");
  f.Int("batch-size", &o.batch_size, "SAC minibatch size");
  f.Int64("buffer-size", &o.buffer_size, "replay buffer capacity (transitions)");
  f.Int("learning-starts", &o.learning_starts, "transitions with uniform random actions first");
  f.Double("gamma", &o.gamma, "discount");
  f.Double("tau", &o.tau, "Polyak coefficient");
  f.String("hidden", &hidden, "hidden layer widths of actor and critics");
  f.Int("max-policy-lag", &o.max_policy_lag,
        "transitions whose gradient steps may follow the next action (0: synchronous, as SB3)");
  f.String("flat-time-limit", &flat_time_limit,
           "sac: bootstrap (SPEC.md §2.2: the way-point budget truncates, unseen) | observed (the budget left "
           "is observed and its end is terminal; docs/results.md)");
  f.Double("flat-action-bound", &flat_action_bound,
           "sac: the largest |dx|, |dz| of one action, m, in (0, 0.5] (SPEC.md §2.2: 0.05; 0.5 is one BT "
           "MoveRelative's bound, docs/results.md)");
  f.Bool("observe-budget", &o.task.bt_budget_observed,
         "bt-sac on obstacle2d tasks: each AN also observes the way-point budget left (not SPEC.md's "
         "observation; docs/results.md)");
  f.Bool("one-hot-index", &o.one_hot_index, "bt-sac: observe the AN index one-hot instead of as a scalar");
  f.Int("bo-initial-points", &o.bo_initial_points, "bt-bo: Latin-hypercube points per context before the first GP");
  f.String("format", &format, "stdout format: text | jsonl");
  f.String("out", &out_dir, "also write curve.csv and evaluation.csv into this directory");
  f.Int("progress-every", &progress, "episodes between progress lines on stderr (0: none)");
  f.String("db", &db, "record the run (episodes, curve, checkpoints, evaluation) in this SQLite file");
  f.Int("checkpoint-every", &checkpoint_every, "with --db: training episodes between checkpoints");
  f.Bool("resume", &resume, "with --db: continue the newest unfinished run with these options");
  f.Int64("run", &run_id, "with --db --resume: continue this run id (its options must match)");
  if (auto exit_code = f.ParseCommandLine(args)) return *exit_code;
  if (!f.positional().empty()) return Fail("train", "unexpected argument '" + f.positional()[0] + "'", 2);
  if (format != "text" && format != "jsonl") {
    return Fail("train", "--format must be text or jsonl, got '" + format + "'", 2);
  }
  o.method = method;
  if (flat_time_limit != config::kFlatTimeLimitBootstrap && flat_time_limit != config::kFlatTimeLimitObserved) {
    return Fail("train", "--flat-time-limit must be bootstrap or observed, got '" + flat_time_limit + "'", 2);
  }
  if (f.Given("flat-time-limit") && method != "sac") {
    return Fail("train", "--flat-time-limit is for --method sac (flat SAC), not " + method, 2);
  }
  o.task.flat_budget_observed = flat_time_limit == config::kFlatTimeLimitObserved;
  if (f.Given("flat-action-bound")) {
    if (method != "sac") return Fail("train", "--flat-action-bound is for --method sac (flat SAC), not " + method, 2);
    o.task.flat_action_bound = flat_action_bound;
  }
  if (o.task.bt_budget_observed && method != "bt-sac") {
    return Fail("train", "--observe-budget is for --method bt-sac (step-based), not " + method, 2);
  }
  if (auto m = rollout::FindMethod(method);
      m.ok() && (*m)->learner_kind() == rollout::LearnerKind::kBayesianOptimisation) {
    // BT-BO's own defaults: each context evaluated in turn, 200 evaluations per context.
    if (!f.Given("context-order")) context_order = "cycle";
    if (!f.Given("episodes")) o.episodes = train::TrainOptions::BoDefaultEpisodes(o.num_contexts);
  }
  auto order = rollout::ParseContextOrder(context_order);
  if (!order.ok()) return Fail("train", "--context-order: " + order.status().message(), 2);
  o.context_order = *order;
  auto widths = ParseDoubleList(hidden, "--hidden");
  if (!widths.ok()) return Fail("train", widths.status().message(), 2);
  o.hidden.clear();
  for (double w : *widths) {
    if (w < 1 || w != static_cast<int64_t>(w)) return Fail("train", "--hidden widths must be positive integers", 2);
    o.hidden.push_back(static_cast<int64_t>(w));
  }

  if (db.empty() && (resume || run_id != 0 || f.Given("checkpoint-every"))) {
    return Fail("train", "--resume, --run and --checkpoint-every need --db", 2);
  }
  if (run_id != 0 && !resume) return Fail("train", "--run needs --resume", 2);
  // A validation-trained run is told apart in the database by its context sets (training =
  // validation); the named pivoting sets are not yet.
  if (!db.empty() && !o.task.training_set.empty() && o.task.training_set != train::kValidationTrainingSet) {
    return Fail("train", "--training-set " + o.task.training_set +
                             " is not recorded in a results database yet; run without --db", 2);
  }
  if (checkpoint_every < 1) return Fail("train", "--checkpoint-every must be >= 1", 2);

  // With --db the trainer lives in a RecordedRun (restored from its checkpoint when resuming).
  std::unique_ptr<storage::ResultStore> store;
  std::unique_ptr<runner::RecordedRun> recorded;
  std::unique_ptr<train::Trainer> plain;
  if (!db.empty()) {
    if (Status s = o.Validate(); !s.ok()) return Fail("train", s.message(), 2);
    auto candidates = MatchingUnfinishedRuns(db, o);
    if (!candidates.ok()) return Fail("train", candidates.status().message(), 2);
    if (resume) {
      if (run_id == 0) {
        if (candidates->empty()) {
          return Fail("train", "nothing to resume: " + db + " has no unfinished run with these options "
                               "(see `btrl query runs --db " + db + "`)", 2);
        }
        run_id = candidates->front();
      }
    } else if (!candidates->empty()) {
      std::fprintf(stderr, "btrl train: note: run %lld in %s has the same options and is unfinished; "
                   "--resume continues it. Starting a new run.\n",
                   static_cast<long long>(candidates->front()), db.c_str());
    }
    auto opened = storage::ResultStore::Open(db, {.create_if_missing = !resume});
    if (!opened.ok()) return Fail("train", opened.status().message(), 2);
    store = std::move(*opened);
    if (!resume) {
      auto probe = train::BuildRunSetup(o);  // a bad tree or method is refused before any row is written
      if (!probe.ok()) return Fail("train", probe.status().message(), 2);
      const std::string config_text = config::ToText(train::SweepConfigFor(o, checkpoint_every));
      auto rows = scheduler::RecordSweep(store.get(), "btrl train", config_text, {train::RunSpecFor(o)});
      if (!rows.ok()) return Fail("train", rows.status().message(), 1);
      run_id = rows->runs[0];
    }
    runner::RecordedRunOptions ro;
    ro.checkpoint_every = checkpoint_every;
    auto rr = runner::RecordedRun::Open(store.get(), run_id, o, ro);
    if (!rr.ok()) return Fail("train", rr.status().message(), rr.status().code() == StatusCode::kNotFound ? 2 : 1);
    recorded = std::move(*rr);
    std::fprintf(stderr, "btrl train: run %lld in %s%s\n", static_cast<long long>(run_id), db.c_str(),
                 recorded->resumed_from() > 0
                     ? (" resumed at episode " + std::to_string(recorded->resumed_from())).c_str()
                     : "");
  } else {
    auto trainer = train::Trainer::Create(o);
    if (!trainer.ok()) return Fail("train", trainer.status().message(), 2);
    plain = std::move(*trainer);
  }
  train::Trainer& t = recorded ? recorded->trainer() : *plain;
  const bool jsonl = format == "jsonl";
  const rollout::SeedPlan& seeds = t.seeds();
  if (!jsonl) {
    std::printf("# btrl train task=%s method=%s contexts=%d seed=%lld episodes=%d K=%d tree=%s\n",
                o.task.name.c_str(), method.c_str(), o.num_contexts, static_cast<long long>(o.seed),
                o.episodes, o.task.num_actions, t.task().tree_source().c_str());
    std::printf("# seeds contexts=%llu init=%llu episodes=%llu replay=%llu update=%llu context_order=%s\n",
                static_cast<unsigned long long>(seeds.contexts),
                static_cast<unsigned long long>(seeds.init),
                static_cast<unsigned long long>(seeds.episodes),
                static_cast<unsigned long long>(seeds.replay),
                static_cast<unsigned long long>(seeds.update),
                std::string(rollout::ContextOrderName(o.context_order)).c_str());
    for (size_t i = 0; i < t.training_contexts().size(); ++i) {
      std::printf("train_context %zu %s\n", i,
                  tasks::FormatContext(t.task().context_space(), t.training_contexts()[i]).c_str());
    }
  }
  const int first_episode = t.episodes_done();
  Printer printer(jsonl, o.episodes, progress, first_episode);
  for (const CurvePoint& p : t.curve()) printer.OnCurvePoint(p);  // restored from a checkpoint
  StatusOr<Evaluation> eval = Evaluation{};
  if (recorded) {
    eval = recorded->Run(&printer);
  } else if (Status s = t.TrainAll(&printer); s.ok()) {
    eval = t.Evaluate(t.validation_contexts());
  } else {
    eval = s;
  }
  if (!eval.ok()) return Fail("train", eval.status().message(), 1);
  const double train_secs = printer.Elapsed();
  printer.PrintEvaluation(t.task(), *eval);
  if (const auto* bo = dynamic_cast<const train::BoLearner*>(&t.learner())) PrintBoContexts(t, *bo, jsonl);
  printer.PrintSummary(*eval, t.curve());
  std::fprintf(stderr, "trained %d episodes (%lld transitions, %lld gradient steps) in %.1f s: %.1f episodes/s\n",
               t.episodes_done() - first_episode, static_cast<long long>(t.env_steps()),
               static_cast<long long>(t.learner().gradient_steps()), train_secs,
               (t.episodes_done() - first_episode) / std::max(train_secs, 1e-9));
  if (const auto* bo = dynamic_cast<const train::BoLearner*>(&t.learner()); bo != nullptr && bo->num_contexts() > 0) {
    double fit = 0, acquisition = 0;
    for (int i = 0; i < bo->num_contexts(); ++i) {
      fit += bo->optimiser(i).stats().fit_seconds;
      acquisition += bo->optimiser(i).stats().acquisition_seconds;
    }
    const int n = bo->num_contexts();
    std::fprintf(stderr, "bt-bo: %d contexts, %d evaluations each: %.2f s per context wall, of which the optimiser "
                 "%.2f s (GP fits %.2f s, expected improvement %.2f s)\n",
                 n, (t.episodes_done() - first_episode) / n, train_secs / n, (fit + acquisition) / n, fit / n,
                 acquisition / n);
  }
  if (recorded) {
    std::fprintf(stderr, "storage: %d checkpoints + final evaluation in %.3f s = %.2f%% of the run's %.1f s\n",
                 recorded->checkpoints_written(), recorded->storage_seconds(),
                 100.0 * recorded->storage_seconds() / std::max(printer.Elapsed(), 1e-9), printer.Elapsed());
  }
  if (!out_dir.empty()) {
    if (Status s = WriteCsvs(out_dir, t, *eval); !s.ok()) return Fail("train", s.message(), 1);
  }
  return 0;
}

}  // namespace btrl::cli
