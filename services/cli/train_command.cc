// `btrl train`: one run in one process, printing the learning curve and the validation evaluation.
//
// stdout carries results only (text or JSON lines), so the same command and seed give
// byte-identical output; progress, speed and wall time go to stderr.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/common/logging.h"
#include "services/cli/commands.h"
#include "services/cli/flags.h"
#include "core/rl/sac_learner.h"
#include "services/train/trainer.h"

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
  Printer(bool jsonl, int total_episodes, int progress_every)
      : jsonl_(jsonl), total_(total_episodes), progress_every_(progress_every),
        start_(std::chrono::steady_clock::now()) {}

  void OnEpisode(const train::EpisodeRecord& e) override {
    if (progress_every_ <= 0 || (e.episode + 1) % progress_every_ != 0) return;
    const double secs = Elapsed();
    std::fprintf(stderr,
                 "[%5d/%d] %.1f episodes/s  transitions %lld  gradient steps %lld  last curve %s  "
                 "%.1f s\n",
                 e.episode + 1, total_, (e.episode + 1) / secs, static_cast<long long>(e.env_steps),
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

  void PrintEvaluation(const sim::Task& task, const Evaluation& e) {
    for (const train::ContextResult& c : e.contexts) {
      if (jsonl_) {
        std::printf("{\"type\":\"eval\",\"context\":%d,\"h_o\":%s,\"w_o\":%s,\"x_o\":%s,"
                    "\"return\":%s,\"outcome\":\"%s\",\"steps\":%d}\n",
                    c.index, Num(c.context[0]).c_str(), Num(c.context[1]).c_str(),
                    Num(c.context[2]).c_str(), Num(c.episode_return).c_str(),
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
  int total_, progress_every_;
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
  eval << "context,h_o,w_o,x_o,return,outcome,steps\n";
  for (const train::ContextResult& c : e.contexts) {
    eval << c.index << "," << Num(c.context[0]) << "," << Num(c.context[1]) << "," << Num(c.context[2])
         << "," << Num(c.episode_return) << "," << tasks::OutcomeName(c.outcome) << "," << c.steps << "\n";
  }
  if (!curve || !eval) return InternalError("could not write the CSV files in " + dir);
  return Status::Ok();
}

}  // namespace

int Fail(const std::string& command, const std::string& message, int code) {
  std::fprintf(stderr, "btrl %s: error: %s\n", command.c_str(), message.c_str());
  return code;
}

int TrainCommand(const std::vector<std::string>& args) {
  train::TrainOptions o;
  std::string method = "bt-sac", format = "text", out_dir, hidden = "256,256";
  int progress = 100;
  bool help = false;
  Flags f("train");
  f.String("task", &o.task.name, "task: obstacle2d | obstacle2d-forbidden");
  f.String("method", &method, "bt-sac (step-based, the paper's) | bt-sac-episode | sac (flat)");
  f.Int("contexts", &o.num_contexts, "number of training contexts (Latin hypercube)");
  f.Int64("seed", &o.seed, "seed index; every random stream of the run derives from it");
  f.Int("episodes", &o.episodes, "training episodes");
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
  f.String("format", &format, "stdout format: text | jsonl");
  f.String("out", &out_dir, "also write curve.csv and evaluation.csv into this directory");
  f.Int("progress-every", &progress, "episodes between progress lines on stderr (0: none)");
  f.Bool("help", &help, "print this help");
  if (Status s = f.Parse(args); !s.ok()) return Fail("train", s.message(), 2);
  if (help) {
    std::fputs(f.Usage().c_str(), stdout);
    return 0;
  }
  if (!f.positional().empty()) return Fail("train", "unexpected argument '" + f.positional()[0] + "'", 2);
  if (format != "text" && format != "jsonl") {
    return Fail("train", "--format must be text or jsonl, got '" + format + "'", 2);
  }
  auto m = train::ParseMethod(method);
  if (!m.ok()) return Fail("train", m.status().message(), 2);
  o.method = *m;
  auto widths = ParseDoubleList(hidden, "--hidden");
  if (!widths.ok()) return Fail("train", widths.status().message(), 2);
  o.hidden.clear();
  for (double w : *widths) {
    if (w < 1 || w != static_cast<int64_t>(w)) return Fail("train", "--hidden widths must be positive integers", 2);
    o.hidden.push_back(static_cast<int64_t>(w));
  }

  auto trainer = train::Trainer::Create(o);
  if (!trainer.ok()) return Fail("train", trainer.status().message(), 2);
  train::Trainer& t = **trainer;
  const bool jsonl = format == "jsonl";
  const train::SeedPlan& seeds = t.seeds();
  if (!jsonl) {
    std::printf("# btrl train task=%s method=%s contexts=%d seed=%lld episodes=%d K=%d tree=%s\n",
                o.task.name.c_str(), method.c_str(), o.num_contexts, static_cast<long long>(o.seed),
                o.episodes, o.task.num_actions, t.task().tree_source().c_str());
    std::printf("# seeds contexts=%llu init=%llu episodes=%llu explore=%llu replay=%llu update=%llu\n",
                static_cast<unsigned long long>(seeds.contexts),
                static_cast<unsigned long long>(seeds.init),
                static_cast<unsigned long long>(seeds.episodes),
                static_cast<unsigned long long>(seeds.explore),
                static_cast<unsigned long long>(seeds.replay),
                static_cast<unsigned long long>(seeds.update));
    for (size_t i = 0; i < t.training_contexts().size(); ++i) {
      std::printf("train_context %zu %s\n", i,
                  tasks::FormatContext(t.task().context_space(), t.training_contexts()[i]).c_str());
    }
  }
  Printer printer(jsonl, o.episodes, progress);
  if (Status s = t.TrainAll(&printer); !s.ok()) return Fail("train", s.message(), 1);
  const double train_secs = printer.Elapsed();
  auto eval = t.Evaluate(t.validation_contexts());
  if (!eval.ok()) return Fail("train", eval.status().message(), 1);
  printer.PrintEvaluation(t.task(), *eval);
  printer.PrintSummary(*eval, t.curve());
  std::fprintf(stderr, "trained %d episodes (%lld transitions, %lld gradient steps) in %.1f s: %.1f episodes/s\n",
               t.episodes_done(), static_cast<long long>(t.env_steps()),
               static_cast<long long>(t.learner().num_updates()), train_secs,
               t.episodes_done() / std::max(train_secs, 1e-9));
  if (!out_dir.empty()) {
    if (Status s = WriteCsvs(out_dir, t, *eval); !s.ok()) return Fail("train", s.message(), 1);
  }
  return 0;
}

}  // namespace btrl::cli
