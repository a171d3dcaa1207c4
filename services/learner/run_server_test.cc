#include "services/learner/run_server.h"

#include <gtest/gtest.h>

#include "core/rl/math_setup.h"
#include "services/train/testing/tiny_options.h"
#include "services/train/trainer.h"

namespace btrl::learner {
namespace {

// A worker in one process: runs the episode with its own actor and asks the server for every
// action, delivering transitions the way the DDS worker does (with the next request or the end).
class LoopbackWorker {
 public:
  LoopbackWorker(RunServer* server, const train::TrainOptions& o) : server_(server) {
    auto setup = train::BuildRunSetup(o);
    EXPECT_TRUE(setup.ok()) << setup.status();
    setup_ = std::move(*setup);
    auto actor = setup_.method->NewActor(*setup_.task, {.one_hot_index = o.one_hot_index});
    EXPECT_TRUE(actor.ok());
    actor_ = std::move(*actor);
  }

  StatusOr<rollout::EpisodeResult> Run(EpisodeMode mode, int64_t episode_or_version, const tasks::Context& c) {
    struct Sink : rollout::TransitionSink {
      Status Accept(const rollout::Transition& t) override {
        pending = t;
        return Status::Ok();
      }
      std::optional<rollout::Transition> pending;
    } sink;
    struct Remote : rollout::Policy {
      Status Act(std::span<const float> obs, std::span<float> action) override {
        ActionRequest r = base;
        r.step = step++;
        r.obs.assign(obs.begin(), obs.end());
        r.transition = sink->pending;
        sink->pending.reset();
        auto reply = server->Handle(r);
        server->Settle();  // as the service does right after sending the reply
        if (!reply.has_value()) return UnavailableError("held");
        if (reply->code != ReplyCode::kOk) return FailedPreconditionError(reply->message);
        std::copy(reply->action.begin(), reply->action.end(), action.begin());
        return Status::Ok();
      }
      RunServer* server;
      ActionRequest base;
      Sink* sink;
      int step = 0;
    } policy;
    policy.server = server_;
    policy.base.mode = mode;
    policy.base.episode = mode == EpisodeMode::kTrain ? episode_or_version : 0;
    policy.base.eval_version = mode == EpisodeMode::kTrain ? 0 : episode_or_version;
    policy.sink = &sink;
    const bool train = mode == EpisodeMode::kTrain;
    BTRL_ASSIGN_OR_RETURN(auto r, actor_->Run(c, policy, train ? &sink : nullptr));
    if (train) {
      ActionRequest end = policy.base;
      end.step = policy.step;
      end.end = true;
      end.transition = sink.pending;
      auto reply = server_->Handle(end);
      server_->Settle();
      if (!reply.has_value() || reply->code != ReplyCode::kOk) return InternalError("end refused");
    }
    return r;
  }

  const train::RunSetup& setup() const { return setup_; }

 private:
  RunServer* server_;
  train::RunSetup setup_;
  std::unique_ptr<rollout::EpisodeActor> actor_;
};

// The service's run loop in one process: the curve point before episode 0 and after every
// eval_every-th, training episodes in order, the validation evaluation at the end.
struct ServedRun {
  std::vector<double> curve;
  std::vector<double> validation;
  int64_t env_steps = 0;
  int64_t gradient_steps = 0;
};

ServedRun Serve(const train::TrainOptions& o) {
  ServedRun out;
  auto server = RunServer::Create(o, /*checkpoint_every=*/10);
  EXPECT_TRUE(server.ok()) << server.status();
  LoopbackWorker w(server->get(), o);
  const rollout::RunPlan& plan = w.setup().plan;
  auto curve_point = [&](int64_t v) {
    double sum = 0;
    for (const auto& c : plan.training) {
      auto r = w.Run(EpisodeMode::kEvalCurve, v, c);
      EXPECT_TRUE(r.ok()) << r.status();
      sum += r->episode_return;
    }
    out.curve.push_back(sum / plan.training.size());
  };
  curve_point(0);
  for (int64_t e = 0; e < o.episodes; ++e) {
    auto r = w.Run(EpisodeMode::kTrain, e, plan.training[plan.ContextIndexForEpisode(e)]);
    EXPECT_TRUE(r.ok()) << r.status();
    if ((e + 1) % o.eval_every == 0) curve_point(e + 1);
  }
  for (const auto& c : plan.validation) {
    auto r = w.Run(EpisodeMode::kEvalValidation, o.episodes, c);
    EXPECT_TRUE(r.ok()) << r.status();
    out.validation.push_back(r->episode_return);
  }
  out.env_steps = (*server)->env_steps();
  out.gradient_steps = (*server)->gradient_steps();
  return out;
}

// Checks the served run against the in-process Trainer with the same options, float for float.
void ExpectServedEqualsInProcess(const train::TrainOptions& o, const std::string& what) {
  auto t = train::Trainer::Create(o);
  ASSERT_TRUE(t.ok());
  ASSERT_TRUE((*t)->TrainAll(nullptr).ok());
  auto eval = (*t)->Evaluate((*t)->validation_contexts());
  ASSERT_TRUE(eval.ok());
  const ServedRun served = Serve(o);
  ASSERT_EQ(served.curve.size(), (*t)->curve().size()) << what;
  for (size_t i = 0; i < served.curve.size(); ++i) {
    EXPECT_EQ(served.curve[i], (*t)->curve()[i].mean_return) << what << " curve point " << i;
  }
  ASSERT_EQ(served.validation.size(), eval->contexts.size());
  for (size_t i = 0; i < served.validation.size(); ++i) {
    EXPECT_EQ(served.validation[i], eval->contexts[i].episode_return) << what << " validation " << i;
  }
  EXPECT_EQ(served.env_steps, (*t)->env_steps()) << what;
  EXPECT_EQ(served.gradient_steps, (*t)->learner().gradient_steps()) << what;
}

TEST(RunServerTest, CentralInferenceGivesExactlyTheInProcessTrainersResults) {
  rl::ConfigureLearnerMath();
  for (const char* method : {"bt-sac", "bt-sac-episode", "sac"}) {
    train::TrainOptions o = train::testing::TinyOptions(method, /*episodes=*/30, /*eval_every=*/10);
    if (std::string(method) == "sac") o.episodes = 10, o.eval_every = 5;
    ExpectServedEqualsInProcess(o, method);
  }
}

TEST(RunServerTest, APolicyLagIsServedExactlyAsTheInProcessTrainerRunsIt) {
  rl::ConfigureLearnerMath();
  for (int lag : {1, 3}) {
    train::TrainOptions o = train::testing::TinyOptions("bt-sac", /*episodes=*/30, /*eval_every=*/10);
    o.max_policy_lag = lag;
    ExpectServedEqualsInProcess(o, "max_policy_lag " + std::to_string(lag));
  }
}

TEST(RunServerTest, APolicyLagChangesTheActionsButNotTheGradientStepCount) {
  rl::ConfigureLearnerMath();
  train::TrainOptions o = train::testing::TinyOptions("bt-sac", /*episodes=*/30, /*eval_every=*/10);
  const ServedRun sync = Serve(o);
  o.max_policy_lag = 1;
  const ServedRun lagged = Serve(o);
  EXPECT_EQ(lagged.env_steps, sync.env_steps);
  EXPECT_EQ(lagged.gradient_steps, sync.gradient_steps) << "a run's owed steps are all taken by its end";
  EXPECT_NE(lagged.validation, sync.validation) << "acting one update behind must change the actions";
}

TEST(RunServerTest, AReRunEpisodeGetsTheSameActionsAndStoresItsTransitionsOnce) {
  rl::ConfigureLearnerMath();
  train::TrainOptions o = train::testing::TinyOptions("bt-sac", 5, 0);
  auto server = RunServer::Create(o, 100);
  ASSERT_TRUE(server.ok());
  LoopbackWorker w(server->get(), o);
  const auto& c = w.setup().plan.training[w.setup().plan.ContextIndexForEpisode(0)];
  // A first attempt that dies after its first action: ask for step 0 only.
  ActionRequest first;
  first.episode = 0;
  first.step = 0;
  std::vector<float> obs0;
  {
    struct Capture : rollout::Policy {
      Status Act(std::span<const float> obs, std::span<float> action) override {
        seen.assign(obs.begin(), obs.end());
        return CancelledError("worker died");
      }
      std::vector<float> seen;
    } capture;
    auto setup = train::BuildRunSetup(o);
    auto actor = setup->method->NewActor(*setup->task, {});
    (void)(*actor)->Run(c, capture, nullptr);
    obs0 = capture.seen;
  }
  first.obs = obs0;
  auto a1 = (*server)->Handle(first);
  ASSERT_TRUE(a1.has_value() && a1->code == ReplyCode::kOk);
  // The re-run: the whole episode from step 0.
  auto r = w.Run(EpisodeMode::kTrain, 0, c);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ((*server)->episodes_done(), 1);
  EXPECT_EQ((*server)->env_steps(), r->transitions);
  // Its end delivered again (the summary was lost): acknowledged, nothing stored twice.
  ActionRequest end;
  end.episode = 0;
  end.end = true;
  auto again = (*server)->Handle(end);
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(again->code, ReplyCode::kOk);
  EXPECT_EQ((*server)->env_steps(), r->transitions);
}

TEST(RunServerTest, AnAbortedHardwareEpisodeWithNothingInsertedRestartsOnAnotherObservation) {
  rl::ConfigureLearnerMath();
  train::TrainOptions o = train::testing::TinyOptions("bt-sac", 5, 0);
  auto server = RunServer::Create(o, 100);
  ASSERT_TRUE(server.ok());
  LoopbackWorker w(server->get(), o);
  const auto& c = w.setup().plan.training[w.setup().plan.ContextIndexForEpisode(0)];
  std::vector<float> obs0;
  {
    struct Capture : rollout::Policy {
      Status Act(std::span<const float> obs, std::span<float>) override {
        seen.assign(obs.begin(), obs.end());
        return CancelledError("aborted");
      }
      std::vector<float> seen;
    } capture;
    auto setup = train::BuildRunSetup(o);
    auto actor = setup->method->NewActor(*setup->task, {});
    (void)(*actor)->Run(c, capture, nullptr);
    obs0 = capture.seen;
  }
  // The aborted attempt: two actions served for a slightly different observation, its
  // transitions held back by the worker (none delivered).
  ActionRequest first;
  first.episode = 0;
  first.step = 0;
  first.obs = obs0;
  first.obs[0] += 0.001f;  // a robot measures x_1 a little differently each time
  auto a0 = (*server)->Handle(first);
  ASSERT_TRUE(a0.has_value() && a0->code == ReplyCode::kOk);
  first.step = 1;
  auto a1 = (*server)->Handle(first);
  ASSERT_TRUE(a1.has_value() && a1->code == ReplyCode::kOk);
  // The re-run with the true observations: accepted from step 0, and the run is as if the aborted
  // attempt never happened.
  auto r = w.Run(EpisodeMode::kTrain, 0, c);
  ASSERT_TRUE(r.ok()) << r.status();
  EXPECT_EQ((*server)->episodes_done(), 1);
  EXPECT_EQ((*server)->env_steps(), r->transitions);
  auto fresh = RunServer::Create(o, 100);
  ASSERT_TRUE(fresh.ok());
  LoopbackWorker w2(fresh->get(), o);
  auto clean = w2.Run(EpisodeMode::kTrain, 0, c);
  ASSERT_TRUE(clean.ok());
  EXPECT_EQ(r->episode_return, clean->episode_return) << "the restart used the same exploration stream";
  EXPECT_EQ((*server)->env_steps(), (*fresh)->env_steps());
}

TEST(RunServerTest, AnEpisodeLostAfterItsSuccessorStartedIsReplayedFromItsCache) {
  // The scheduler leases episode e + 1 before e's summary is back; if e's worker dies between
  // its end and its summary, e is re-run while e + 1 is already being served.
  rl::ConfigureLearnerMath();
  train::TrainOptions o = train::testing::TinyOptions("bt-sac", 5, 0);
  auto server = RunServer::Create(o, 100);
  ASSERT_TRUE(server.ok());
  LoopbackWorker w(server->get(), o);
  const rollout::RunPlan& plan = w.setup().plan;
  auto run = [&](int64_t e) { return w.Run(EpisodeMode::kTrain, e, plan.training[plan.ContextIndexForEpisode(e)]); };
  auto first0 = run(0);
  ASSERT_TRUE(first0.ok()) << first0.status();
  auto first1 = run(1);
  ASSERT_TRUE(first1.ok()) << first1.status();
  const int64_t steps = (*server)->env_steps();
  const int64_t grads = (*server)->gradient_steps();
  auto again0 = run(0);
  ASSERT_TRUE(again0.ok()) << again0.status();
  EXPECT_EQ(again0->episode_return, first0->episode_return) << "the same actions are served again";
  auto again1 = run(1);
  ASSERT_TRUE(again1.ok()) << again1.status();
  EXPECT_EQ(again1->episode_return, first1->episode_return);
  EXPECT_EQ((*server)->env_steps(), steps) << "nothing is inserted twice";
  EXPECT_EQ((*server)->gradient_steps(), grads);
  EXPECT_EQ((*server)->episodes_done(), 2);
  EXPECT_GT((*server)->counters().duplicates, 0u);
  ASSERT_TRUE(run(2).ok());
  EXPECT_FALSE(run(0).ok()) << "two episodes later, episode 0 is no longer kept";
  EXPECT_GT((*server)->counters().stale, 0u);
}

TEST(RunServerTest, BadRequestsAreRejectedCountedAndChangeNothing) {
  rl::ConfigureLearnerMath();
  train::TrainOptions o = train::testing::TinyOptions("bt-sac", 5, 0);
  auto server = RunServer::Create(o, 100);
  ASSERT_TRUE(server.ok());
  RunServer& s = **server;
  ActionRequest r;
  r.episode = 0;
  r.obs = {0.2f, 0.1f, 0.4f, 1.0f, 0.0f, std::nanf("")};
  EXPECT_EQ(s.Handle(r)->code, ReplyCode::kRejected);
  r.obs = std::vector<float>(300, 0.0f);
  EXPECT_EQ(s.Handle(r)->code, ReplyCode::kRejected);
  r.obs = {0.2f, 0.1f, 0.4f, 1.0f, 0.0f, 0.05f};
  r.episode = 99;
  EXPECT_EQ(s.Handle(r)->code, ReplyCode::kRejected) << "beyond the budget";
  r.episode = 3;
  EXPECT_FALSE(s.Handle(r).has_value()) << "a later episode waits for its predecessor";
  ActionRequest ev;
  ev.mode = EpisodeMode::kEvalCurve;
  ev.obs = r.obs;
  ev.eval_version = 3;  // not an evaluation point (eval_every 0): only 0 and the last
  EXPECT_EQ(s.Handle(ev)->code, ReplyCode::kRejected);
  ev.eval_version = 1000;
  EXPECT_EQ(s.Handle(ev)->code, ReplyCode::kRejected);
  ev.eval_version = 0;
  EXPECT_EQ(s.Handle(ev)->code, ReplyCode::kOk);
  // A transition that was never served.
  ActionRequest t;
  t.episode = 0;
  t.step = 1;
  t.obs = r.obs;
  t.transition = rollout::Transition{r.obs, {0.1f, 0.1f}, 1.0, r.obs, false, 1, 0};
  EXPECT_EQ(s.Handle(t)->code, ReplyCode::kRejected);
  EXPECT_EQ(s.env_steps(), 0);
  EXPECT_GE(s.counters().malformed, 3u);
  EXPECT_GE(s.counters().future, 2u);
}

TEST(RunServerTest, BtBoIsServedExactlyAsTheInProcessTrainerRunsIt) {
  rl::ConfigureLearnerMath();
  ExpectServedEqualsInProcess(train::testing::TinyBoOptions(/*evaluations_per_context=*/6, /*eval_every=*/6), "bt-bo");
}

TEST(RunServerTest, ABtBoRunResumesOnAnotherServerFromItsCheckpointExactly) {
  rl::ConfigureLearnerMath();
  const train::TrainOptions o = train::testing::TinyBoOptions(/*evaluations_per_context=*/7, /*eval_every=*/7);
  const ServedRun straight = Serve(o);
  auto first = RunServer::Create(o, /*checkpoint_every=*/8);
  ASSERT_TRUE(first.ok());
  std::optional<CheckpointOut> last;
  std::string rows;  // the replay log: every checkpoint's new rows appended
  {
    LoopbackWorker w(first->get(), o);
    const rollout::RunPlan& plan = w.setup().plan;
    for (int64_t e = 0; e < 16; ++e) {
      ASSERT_TRUE(w.Run(EpisodeMode::kTrain, e, plan.training[plan.ContextIndexForEpisode(e)]).ok());
      EXPECT_FALSE((*first)->TakeWeights().has_value()) << "bt-bo has no network to publish";
      if (auto c = (*first)->TakeCheckpoint()) {
        EXPECT_EQ(c->replay_first_row, static_cast<int64_t>(rows.size()) / 53);  // 3 + 6 + 1 + 3 floats + 1 byte
        rows += c->replay_rows;
        last = std::move(c);
      }
    }
  }
  ASSERT_TRUE(last.has_value());
  EXPECT_EQ(last->episodes_done, 16);
  checkpoint::LearnerState state;
  ASSERT_TRUE(state.ParseFromString(last->learner_state));
  auto resumed = RunServer::Create(o, 8);
  ASSERT_TRUE(resumed.ok());
  ASSERT_TRUE((*resumed)->Restore(state, rows, 16).ok());
  LoopbackWorker w(resumed->get(), o);
  const rollout::RunPlan& plan = w.setup().plan;
  for (int64_t e = 16; e < o.episodes; ++e) {
    ASSERT_TRUE(w.Run(EpisodeMode::kTrain, e, plan.training[plan.ContextIndexForEpisode(e)]).ok());
  }
  for (size_t i = 0; i < plan.validation.size(); ++i) {
    auto r = w.Run(EpisodeMode::kEvalValidation, o.episodes, plan.validation[i]);
    ASSERT_TRUE(r.ok()) << r.status();
    EXPECT_EQ(r->episode_return, straight.validation[i]) << i;
  }
  EXPECT_EQ((*resumed)->env_steps(), straight.env_steps);
}

}  // namespace
}  // namespace btrl::learner
