// `btrl rollout`: one episode of a task for a given context and theta — the parameter values of
// all parameterized ANs — printing the AN sequence, the way-points (CSV on request), each
// transition's reward, the return and the outcome. How users debug a tree and replay a theta.
// `--log FILE` also records every node status transition: FILE.btlog in BehaviorTree.CPP's
// FileLogger2 format (Groot2 replays it), FILE.txt as one line per transition.
#include <cstdio>
#include <fstream>
#include <memory>

#include "core/bt/action_observer.h"
#include "core/bt/btlog_logger.h"
#include "core/bt/text_logger.h"
#include "core/tasks/obstacle2d_rules.h"
#include "services/cli/commands.h"
#include "services/cli/flags.h"
#include "workers/rollout/episode_runner.h"
#include "workers/rollout/upper_level.h"
#include "workers/sim/task.h"

namespace btrl::cli {
namespace {

struct AnEvent {
  int an_index;
  std::string id;
  int first_step;  // way-points executed before it started
};

// Prints AN starts/ends and splits the rewards by parameterized AN, as transitions would.
class TraceObserver : public bt::ActionObserver {
 public:
  TraceObserver(rollout::EpisodeWorld* world, bool print)
      : world_(world), print_(print), state_(world->state_dim()), names_(world->StateNames()) {}

  void OnActionStart(const bt::ActionInfo& a, std::span<const double> theta) override {
    if (a.an_index > 0) {
      const double r = world_->TakeReward();
      if (!transition_rewards_.empty()) transition_rewards_.back() += r;
      transition_rewards_.push_back(0);
    }
    events_.push_back({a.an_index, a.node_id, world_->steps()});
    if (!print_) return;
    world_->State(state_);
    std::printf("an %d %s start line=%d step=%d", a.an_index, a.node_id.c_str(), a.line, world_->steps());
    for (size_t k = 0; k < state_.size(); ++k) std::printf(" %s=%.4f", names_[k].c_str(), state_[k]);
    if (a.action != nullptr) {
      for (size_t j = 0; j < theta.size(); ++j) {
        std::printf(" %s=%.4f", a.action->components[j].name.c_str(), theta[j]);
      }
    }
    std::printf("\n");
  }
  void OnActionEnd(const bt::ActionInfo& a, bt::NodeStatus result, bool halted) override {
    if (!print_) return;
    std::printf("an %d %s end %s step=%d\n", a.an_index, a.node_id.c_str(),
                halted ? "HALTED" : bt::NodeStatusName(result), world_->steps());
  }
  void Finish() {
    const double r = world_->TakeReward();
    if (!transition_rewards_.empty()) transition_rewards_.back() += r;
  }

  const std::vector<double>& transition_rewards() const { return transition_rewards_; }
  const std::vector<AnEvent>& events() const { return events_; }

 private:
  rollout::EpisodeWorld* world_;
  bool print_;
  std::vector<float> state_;
  std::vector<std::string> names_;
  std::vector<double> transition_rewards_;
  std::vector<AnEvent> events_;
};

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() > suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The --log file: a .btlog or a .txt transition log attached to the episode's instance.
class EpisodeLog {
 public:
  Status Open(const std::string& path, const bt::Tree& tree, bt::TreeInstance& instance,
              int64_t clock_origin_micros) {
    path_ = path;
    if (EndsWith(path, ".btlog")) {
      BTRL_ASSIGN_OR_RETURN(btlog_, bt::BtlogLogger::Open(
                                        path, tree, {.clock_origin_micros = clock_origin_micros}));
      instance.SetStatusObserver(btlog_.get());
      return Status::Ok();
    }
    text_file_.open(path, std::ios::binary | std::ios::trunc);
    if (!text_file_) return NotFoundError("cannot create log file " + path);
    text_ = std::make_unique<bt::TextLogger>(tree, text_file_, clock_origin_micros);
    instance.SetStatusObserver(text_.get());
    return Status::Ok();
  }
  // Closes the file; the number of transitions written.
  StatusOr<int64_t> Close() {
    if (btlog_ != nullptr) {
      BTRL_RETURN_IF_ERROR(btlog_->Close());
      return btlog_->transitions();
    }
    text_file_.close();
    if (!text_file_) return DataLossError("cannot write log file " + path_);
    return text_->transitions();
  }

 private:
  std::string path_;
  std::unique_ptr<bt::BtlogLogger> btlog_;
  std::ofstream text_file_;
  std::unique_ptr<bt::TextLogger> text_;
};

}  // namespace

int RolloutCommand(const std::vector<std::string>& args) {
  rollout::TaskOptions task_options;
  std::string context_text, theta_text;
  bool csv = false;
  std::string log_path;
  Flags f("rollout");
  f.String("task", &task_options.name, "task: obstacle2d | obstacle2d-forbidden");
  f.Int("K", &task_options.num_actions, "parameterized MoveRelative actions in the tree (3..6)");
  f.String("tree", &task_options.tree_file, "a BT.CPP v4 XML file instead of the built-in tree");
  f.String("context", &context_text, "the context, comma-separated (obstacle2d: h_o,w_o,x_o)");
  f.String("theta", &theta_text, "all parameterized ANs' values in order, e.g. 1.dx,1.dz,2.dx,...");
  f.String("tree-id", &task_options.tree_id,
           "the BehaviorTree to run of a multi-tree --tree document (default: main_tree_to_execute)");
  f.Bool("csv", &csv, "print the way-points as CSV (step,x,z,d,reward,an) instead of the trace");
  f.String("log", &log_path,
           "record every node status transition: FILE.btlog (Groot2 replay, BT.CPP FileLogger2 "
           "format) or FILE.txt (a line per transition)");
  if (auto exit_code = f.ParseCommandLine(args)) return *exit_code;
  if (!log_path.empty() && !EndsWith(log_path, ".btlog") && !EndsWith(log_path, ".txt")) {
    return Fail("rollout", "--log " + log_path + ": the file name must end in .btlog (Groot2 "
                           "replay) or .txt (text)", 2);
  }
  auto task = sim::MakeTask(task_options);
  if (!task.ok()) return Fail("rollout", task.status().message(), 2);
  const bt::ParameterSpace& space = (*task)->tree().parameter_space();
  if (context_text.empty()) return Fail("rollout", "--context is required", 2);
  auto context = ParseDoubleList(context_text, "--context");
  if (!context.ok()) return Fail("rollout", context.status().message(), 2);
  if (Status s = (*task)->context_space().Validate(*context); !s.ok()) {
    return Fail("rollout", "--context: " + s.message(), 2);
  }
  std::vector<double> theta(space.total_components(), 0.0);
  if (!theta_text.empty()) {
    auto parsed = ParseDoubleList(theta_text, "--theta");
    if (!parsed.ok()) return Fail("rollout", parsed.status().message(), 2);
    theta = *parsed;
  }
  const std::vector<std::string> names = space.ComponentNames();
  if (static_cast<int>(theta.size()) != space.total_components()) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "" : ",") + n;
    return Fail("rollout", "--theta needs " + std::to_string(space.total_components()) +
                               " values (" + list + "), got " + std::to_string(theta.size()), 2);
  }
  for (const bt::ParameterizedAction& an : space.actions()) {
    for (size_t j = 0; j < an.components.size(); ++j) {
      const int k = space.offset(an.index) + static_cast<int>(j);
      const bt::ParamComponent& pc = an.components[j];
      if (theta[k] < pc.lo || theta[k] > pc.hi) {
        const double clipped = std::min(std::max(theta[k], pc.lo), pc.hi);
        std::fprintf(stderr, "btrl rollout: warning: theta %s = %g is outside [%g, %g]; clipped to %g\n",
                     names[k].c_str(), theta[k], pc.lo, pc.hi, clipped);
        theta[k] = clipped;
      }
    }
  }

  auto world_owner = (*task)->NewWorld();
  rollout::EpisodeWorld* world = world_owner.get();
  world->RecordTrace(csv);
  if (Status s = world->Reset(*context); !s.ok()) return Fail("rollout", s.message(), 2);
  rollout::FixedThetaSource source(space, theta);
  TraceObserver observer(world, !csv);
  if (!csv) {
    std::printf("# rollout task=%s tree=%s %s\n", (*task)->name().c_str(),
                (*task)->tree_source().c_str(),
                tasks::FormatContext((*task)->context_space(), *context).c_str());
  }
  auto instance = (*task)->tree().Instantiate(
      {.host = world, .params = &source, .observer = &observer, .clock = &world->clock()});
  if (!instance.ok()) return Fail("rollout", instance.status().message(), 1);
  EpisodeLog log;
  if (!log_path.empty()) {
    if (Status s = log.Open(log_path, (*task)->tree(), **instance, world->clock().NowMicros());
        !s.ok()) {
      return Fail("rollout", "--log: " + s.message(), 2);
    }
  }
  auto summary = rollout::RunEpisode(**instance, *world);
  if (!summary.ok()) return Fail("rollout", summary.status().message(), 1);
  observer.Finish();
  if (!log_path.empty()) {
    (*instance)->SetStatusObserver(nullptr);
    auto written = log.Close();
    if (!written.ok()) return Fail("rollout", "--log: " + written.status().message(), 1);
    std::fprintf(stderr, "btrl rollout: %lld status transitions written to %s\n",
                 static_cast<long long>(*written), log_path.c_str());
  }

  if (csv) {
    const rollout::TraceTable trace = world->Trace();
    if (trace.columns.empty()) return Fail("rollout", "task " + (*task)->name() + " records no trace", 2);
    std::printf("step");
    for (const std::string& c : trace.columns) std::printf(",%s", c.c_str());
    std::printf(",an\n");
    size_t ev = 0;
    const auto& events = observer.events();
    for (size_t k = 0; k < trace.rows.size(); ++k) {
      while (ev + 1 < events.size() && events[ev + 1].first_step <= static_cast<int>(k)) ++ev;
      std::printf("%zu", k + 1);
      for (double v : trace.rows[k]) std::printf(",%.6f", v);
      std::printf(",%s\n", events.empty() ? "" : events[ev].id.c_str());
    }
    return 0;
  }
  for (size_t i = 0; i < observer.transition_rewards().size(); ++i) {
    std::printf("transition %zu reward=%.6f\n", i + 1, observer.transition_rewards()[i]);
  }
  std::printf("return=%.6f outcome=%s steps=%d\n", world->episode_return(),
              std::string(tasks::OutcomeName(summary->outcome)).c_str(), summary->steps);
  return 0;
}

}  // namespace btrl::cli
