#include "services/config/sweep_config.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>

namespace btrl::config {
namespace {

constexpr const char* kMinimal = R"pb(
  task: "obstacle2d"
  methods: ["bt-sac", "sac"]
  num_contexts: [1, 5, 10, 20, 30]
)pb";

TEST(SweepConfigTest, MinimalConfigGetsTheDocumentedDefaults) {
  auto loaded = SweepConfigFromText(kMinimal, "table1.pbtxt");
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  const SweepConfig& c = loaded->config;
  EXPECT_EQ(loaded->text, kMinimal);
  EXPECT_EQ(c.num_seeds(), 10);
  EXPECT_EQ(c.base_seed(), 0);
  EXPECT_EQ(c.episodes(), 2000);
  ASSERT_EQ(c.num_actions_size(), 1);
  EXPECT_EQ(c.num_actions(0), 3);
  EXPECT_EQ(c.checkpoint_every(), 100);
  EXPECT_EQ(c.evaluation().eval_every(), 20);
  EXPECT_EQ(c.evaluation().num_validation(), 20);
  EXPECT_EQ(c.evaluation().validation_seed(), 20250520u);
  EXPECT_DOUBLE_EQ(c.sac().learning_rate(), 3e-4);
  EXPECT_EQ(c.sac().batch_size(), 256);
  EXPECT_EQ(c.sac().buffer_size(), 1000000);
  EXPECT_EQ(c.sac().learning_starts(), 100);
  EXPECT_DOUBLE_EQ(c.sac().tau(), 0.005);
  EXPECT_DOUBLE_EQ(c.sac().gamma(), 0.99);
  EXPECT_EQ(c.sac().gradient_steps(), 1);
  EXPECT_EQ(c.sac().hidden_size(), 2);
  EXPECT_FALSE(c.sac().has_reward_scale()) << "unset means the task's own";
}

TEST(SweepConfigTest, SetFieldsAreKeptNotDefaulted) {
  auto loaded = SweepConfigFromText(
      "task: \"obstacle2d-forbidden\" methods: \"bt-sac-episode\" num_contexts: 20 "
      "num_actions: [3, 4, 5, 6] num_seeds: 3 episodes: 50 sac { tau: 0.01 hidden: [64] reward_scale: 0.1 }",
      "fig4b");
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  EXPECT_EQ(loaded->config.num_actions_size(), 4);
  EXPECT_EQ(loaded->config.num_seeds(), 3);
  EXPECT_DOUBLE_EQ(loaded->config.sac().tau(), 0.01);
  EXPECT_EQ(loaded->config.sac().hidden_size(), 1);
  EXPECT_DOUBLE_EQ(loaded->config.sac().reward_scale(), 0.1);
}

struct BadCase {
  const char* extra;     // appended to a valid config (later singular fields would clash, so
  const char* base;      // `base` replaces the valid start when non-null)
  const char* expected;  // the exact message after "cfg: "
};

TEST(SweepConfigTest, EachBadFieldIsNamedWithWhatIsAllowed) {
  const std::string valid = "task: \"obstacle2d\" methods: \"bt-sac\" num_contexts: 5 ";
  const BadCase cases[] = {
      {"", "methods: \"bt-sac\" num_contexts: 5", "task: required; allowed: obstacle2d, obstacle2d-forbidden, pivoting-sim, pivoting-hw"},
      {"", "task: \"pivot\" methods: \"bt-sac\" num_contexts: 5",
       "task: 'pivot' is not a task; allowed: obstacle2d, obstacle2d-forbidden, pivoting-sim, pivoting-hw"},
      {"", "task: \"obstacle2d\" num_contexts: 5", "methods: required: one or more of bt-sac, bt-sac-episode, sac, bt-bo"},
      {"methods: \"ppo\"", nullptr, "methods[1]: 'ppo' is not a method; allowed: bt-sac, bt-sac-episode, sac, bt-bo"},
      {"methods: \"bt-sac\"", nullptr, "methods[1]: 'bt-sac' is listed twice"},
      {"", "task: \"obstacle2d-forbidden\" methods: \"sac\" num_contexts: 5",
       "methods[0]: 'sac' (flat SAC) only runs on task obstacle2d, not obstacle2d-forbidden"},
      {"", "task: \"obstacle2d\" methods: \"bt-sac\"", "num_contexts: required: training-set sizes in 1..1000"},
      {"num_contexts: 0", nullptr, "num_contexts[1]: 0 is out of range; allowed 1..1000"},
      {"num_contexts: 1001", nullptr, "num_contexts[1]: 1001 is out of range; allowed 1..1000"},
      {"num_contexts: 5", nullptr, "num_contexts[1]: 5 is listed twice"},
      {"num_seeds: 0", nullptr, "num_seeds: 0 is out of range; allowed 1..1000"},
      {"num_seeds: 1001", nullptr, "num_seeds: 1001 is out of range; allowed 1..1000"},
      {"episodes: 0", nullptr, "episodes: 0 is out of range; allowed 1..10000000"},
      {"episodes: 10000001", nullptr, "episodes: 10000001 is out of range; allowed 1..10000000"},
      {"num_actions: [3, 7]", nullptr, "num_actions[1]: 7 is out of range; allowed 3..6"},
      {"num_actions: 2", nullptr, "num_actions[0]: 2 is out of range; allowed 3..6"},
      {"methods: \"sac\" num_actions: [3, 4]", nullptr,
       "num_actions: flat SAC (method 'sac') has no K: list a single value with it"},
      {"checkpoint_every: 0", nullptr, "checkpoint_every: 0 is out of range; allowed 1..10000000"},
      {"evaluation { eval_every: -1 }", nullptr,
       "evaluation.eval_every: -1 is out of range; allowed 0 (no learning curve) or 1..2000 (episodes)"},
      {"episodes: 100 evaluation { eval_every: 101 }", nullptr,
       "evaluation.eval_every: 101 is out of range; allowed 0 (no learning curve) or 1..100 (episodes)"},
      {"evaluation { num_validation: 0 }", nullptr, "evaluation.num_validation: 0 is out of range; allowed 1..1000"},
      {"sac { learning_rate: 0 }", nullptr, "sac.learning_rate: 0 is out of range; allowed (0, 1]"},
      {"sac { learning_rate: nan }", nullptr, "sac.learning_rate: nan is out of range; allowed (0, 1]"},
      {"sac { batch_size: 512 buffer_size: 100 }", nullptr, "sac.batch_size: 512 exceeds sac.buffer_size 100"},
      {"sac { buffer_size: 100 }", nullptr, "sac.batch_size: 256 exceeds sac.buffer_size 100"},
      {"sac { buffer_size: 0 }", nullptr, "sac.buffer_size: 0 is out of range; allowed 1..1000000000"},
      {"sac { learning_starts: -1 }", nullptr, "sac.learning_starts: -1 is out of range; allowed 0..1000000000"},
      {"sac { tau: 0 }", nullptr, "sac.tau: 0 is out of range; allowed (0, 1]"},
      {"sac { tau: 1.5 }", nullptr, "sac.tau: 1.5 is out of range; allowed (0, 1]"},
      {"sac { gamma: 1.01 }", nullptr, "sac.gamma: 1.01 is out of range; allowed [0, 1]"},
      {"sac { gamma: -0.5 }", nullptr, "sac.gamma: -0.5 is out of range; allowed [0, 1]"},
      {"sac { gradient_steps: 0 }", nullptr, "sac.gradient_steps: 0 is out of range; allowed 1..1000"},
      {"sac { hidden: [256, 0] }", nullptr, "sac.hidden[1]: 0 is out of range; allowed 1..4096"},
      {"sac { reward_scale: 0 }", nullptr, "sac.reward_scale: 0 is out of range; allowed (0, inf)"},
      {"sac { reward_scale: -0.01 }", nullptr, "sac.reward_scale: -0.01 is out of range; allowed (0, inf)"},
      // bt-bo: its own budget and order; the fields only SAC reads are refused when no SAC method runs.
      {"bo { evaluations_per_context: 0 }", nullptr, "bo.evaluations_per_context: 0 is out of range; allowed 1..1000000"},
      {"bo { initial_points: 1 }", nullptr, "bo.initial_points: 1 is out of range; allowed 2..1000"},
      {"", "task: \"obstacle2d\" methods: \"bt-bo\" num_contexts: 5 episodes: 1000",
       "episodes: bt-bo runs bo.evaluations_per_context episodes per training context (200 by default; episodes = "
       "that x num_contexts): set bo.evaluations_per_context instead"},
      {"", "task: \"obstacle2d\" methods: \"bt-bo\" num_contexts: 5 context_order: \"uniform\"",
       "context_order: 'uniform': bt-bo evaluates its training contexts in turn (cycle); leave context_order out or "
       "set it to cycle"},
      {"", "task: \"obstacle2d\" methods: \"bt-bo\" num_contexts: 5 max_policy_lag: 1",
       "max_policy_lag: bt-bo takes no gradient steps; leave max_policy_lag out or set it to 0"},
      {"", "task: \"obstacle2d\" methods: \"bt-bo\" num_contexts: [2, 5] bo { evaluations_per_context: 30 } "
           "evaluation { eval_every: 61 }",
       "evaluation.eval_every: 61 is out of range; allowed 0 (no learning curve) or 1..60 (the shortest bt-bo run: "
       "bo.evaluations_per_context x 2 contexts)"},
      // Training on the validation set.
      {"training_set: \"validation\"", nullptr,
       "num_contexts: training_set 'validation' trains on the 20 validation contexts (evaluation.num_validation): "
       "list [20]"},
      {"", "task: \"obstacle2d\" methods: \"bt-sac\" num_contexts: 20 training_set: \"pi_i\"",
       "training_set: 'pi_i': obstacle2d samples its training contexts; it has no named training set (only "
       "'validation': train on the validation contexts)"},
      {"", "task: \"pivoting-sim\" methods: \"bt-sac\" num_contexts: 4 training_set: \"validation\"",
       "training_set: 'validation' is not a training set; allowed: pi_i, pi_es, pi_el"},
      {"flat_time_limit: \"observed\"", nullptr,
       "flat_time_limit: only method 'sac' (flat SAC) has a time limit to treat"},
      {"", "task: \"obstacle2d\" methods: \"sac\" num_contexts: 5 flat_time_limit: \"never\"",
       "flat_time_limit: 'never' is not a time limit; allowed: bootstrap, observed"},
      {"flat_action_bound: 0.2", nullptr, "flat_action_bound: only method 'sac' (flat SAC) takes a flat action"},
      {"", "task: \"obstacle2d\" methods: \"sac\" num_contexts: 5 flat_action_bound: 0.6",
       "flat_action_bound: 0.6 is out of range; allowed (0, 0.5]"},
      {"", "task: \"obstacle2d\" methods: \"sac\" num_contexts: 5 flat_action_bound: 0",
       "flat_action_bound: 0 is out of range; allowed (0, 0.5]"},
      {"", "task: \"pivoting-sim\" methods: \"bt-sac\" num_contexts: 4 observe_budget: true",
       "observe_budget: only the obstacle2d tasks have a way-point budget to observe, not pivoting-sim"},
      {"", "task: \"obstacle2d-forbidden\" methods: \"bt-sac-episode\" num_contexts: 5 observe_budget: true",
       "observe_budget: only method 'bt-sac' (step-based) observes a state; add it to methods or drop the field"},
  };
  for (const BadCase& c : cases) {
    const std::string text = (c.base != nullptr ? std::string(c.base) : valid) + " " + c.extra;
    auto loaded = SweepConfigFromText(text, "cfg");
    ASSERT_FALSE(loaded.ok()) << text;
    EXPECT_EQ(loaded.status().code(), StatusCode::kInvalidArgument);
    EXPECT_EQ(loaded.status().message(), std::string("cfg: ") + c.expected) << text;
  }
}

TEST(SweepConfigTest, PivotingTasksTakeANamedTrainingSetOfFourBoxes) {
  for (const char* task : {"pivoting-sim", "pivoting-hw"}) {
    const std::string ok = std::string("task: \"") + task +
                           "\" methods: [\"bt-sac\"] num_contexts: [4] training_set: \"pi_es\" context_order: \"cycle\"";
    auto loaded = SweepConfigFromText(ok, "p.pbtxt");
    ASSERT_TRUE(loaded.ok()) << loaded.status();
    EXPECT_EQ(loaded->config.training_set(), "pi_es");
    auto bad_set = SweepConfigFromText(std::string("task: \"") + task +
                                           "\" methods: [\"bt-sac\"] num_contexts: [4] training_set: \"pi_x\"",
                                       "p.pbtxt");
    ASSERT_FALSE(bad_set.ok());
    EXPECT_NE(bad_set.status().message().find("training_set: 'pi_x' is not a training set; allowed: pi_i, pi_es, pi_el"),
              std::string::npos)
        << bad_set.status();
    auto bad_n = SweepConfigFromText(std::string("task: \"") + task + "\" methods: [\"bt-sac\"] num_contexts: [5]", "p.pbtxt");
    ASSERT_FALSE(bad_n.ok());
    EXPECT_NE(bad_n.status().message().find("num_contexts"), std::string::npos) << bad_n.status();
  }
  auto obstacle = SweepConfigFromText("task: \"obstacle2d\" methods: [\"bt-sac\"] num_contexts: [4] training_set: \"pi_i\"",
                                      "o.pbtxt");
  ASSERT_FALSE(obstacle.ok());
  EXPECT_NE(obstacle.status().message().find("no named training set"), std::string::npos) << obstacle.status();
  auto validation = SweepConfigFromText("task: \"obstacle2d\" methods: [\"bt-sac\"] num_contexts: [20] training_set: \"validation\"",
                                        "o.pbtxt");
  EXPECT_TRUE(validation.ok()) << validation.status();
}

TEST(SweepConfigTest, BtBoGetsItsDocumentedDefaultsAndMixesWithTheSacMethods) {
  auto loaded = SweepConfigFromText("task: \"obstacle2d\" methods: [\"bt-bo\"] num_contexts: [1, 5]", "bo.pbtxt");
  ASSERT_TRUE(loaded.ok()) << loaded.status();
  EXPECT_EQ(loaded->config.bo().evaluations_per_context(), 200);
  EXPECT_EQ(loaded->config.bo().initial_points(), 10);
  // With a SAC method beside it, episodes and context_order are the SAC runs'.
  auto mixed = SweepConfigFromText(
      "task: \"obstacle2d\" methods: [\"bt-sac\", \"bt-bo\"] num_contexts: [20] training_set: \"validation\" "
      "episodes: 1000 context_order: \"uniform\" bo { evaluations_per_context: 50 initial_points: 5 }",
      "mixed.pbtxt");
  ASSERT_TRUE(mixed.ok()) << mixed.status();
  EXPECT_EQ(mixed->config.training_set(), "validation");
  EXPECT_EQ(mixed->config.bo().initial_points(), 5);
  auto other_validation = SweepConfigFromText(
      "task: \"obstacle2d\" methods: [\"sac\"] num_contexts: [8] training_set: \"validation\" "
      "evaluation { num_validation: 8 }",
      "v.pbtxt");
  EXPECT_TRUE(other_validation.ok()) << other_validation.status();
}

TEST(SweepConfigTest, SyntaxErrorsGiveFileLineAndColumn) {
  auto unquoted = SweepConfigFromText("task: \"obstacle2d\"\nmethods: bt-sac\n", "a.pbtxt");
  ASSERT_FALSE(unquoted.ok());
  EXPECT_EQ(unquoted.status().message().rfind("a.pbtxt:2:10: ", 0), 0u) << unquoted.status();
  auto unknown = SweepConfigFromText("task: \"obstacle2d\"\n\n  methodz: \"bt-sac\"\n", "b.pbtxt");
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.status().message().rfind("b.pbtxt:3:10: ", 0), 0u) << unknown.status();
  EXPECT_NE(unknown.status().message().find("methodz"), std::string::npos) << unknown.status();
  auto twice = SweepConfigFromText("task: \"obstacle2d\"\ntask: \"obstacle2d\"\n", "c.pbtxt");
  ASSERT_FALSE(twice.ok());
  EXPECT_EQ(twice.status().message().rfind("c.pbtxt:2:", 0), 0u) << twice.status();
  auto unclosed = SweepConfigFromText("sac {\n  tau: 0.1\n", "d.pbtxt");
  ASSERT_FALSE(unclosed.ok());
  EXPECT_EQ(unclosed.status().message().rfind("d.pbtxt:3:", 0), 0u) << unclosed.status();
}

TEST(SweepConfigTest, CanonicalTextParsesBackToTheSameConfig) {
  SweepConfig c = WithDefaults(*ParseSweepConfig(kMinimal, "x"));
  c.set_name("table 1 \"replica\"");
  const std::string text = ToText(c);
  EXPECT_NE(text.find("num_contexts: [1, 5, 10, 20, 30]"), std::string::npos) << text;
  auto back = ParseSweepConfig(text, "canonical");
  ASSERT_TRUE(back.ok()) << back.status();
  EXPECT_EQ(back->SerializeAsString(), c.SerializeAsString());
  EXPECT_EQ(ToText(*back), text);
}

TEST(SweepConfigTest, LoadNamesTheFile) {
  const std::string path = ::testing::TempDir() + "/sweep_config_test.pbtxt";
  std::ofstream(path) << "task: \"obstacle2d\" methods: \"bt-sac\" num_contexts: 5 sac { tau: 2 }";
  auto loaded = LoadSweepConfig(path);
  ASSERT_FALSE(loaded.ok());
  EXPECT_EQ(loaded.status().message(), path + ": sac.tau: 2 is out of range; allowed (0, 1]");
  std::remove(path.c_str());
  auto missing = LoadSweepConfig(path);
  EXPECT_EQ(missing.status().code(), StatusCode::kNotFound);
  EXPECT_EQ(missing.status().message(), path + ": cannot read the sweep config");
}

}  // namespace
}  // namespace btrl::config
