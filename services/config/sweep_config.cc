#include "services/config/sweep_config.h"

#include <google/protobuf/io/tokenizer.h>
#include <google/protobuf/text_format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

namespace btrl::config {
namespace {

constexpr const char* kTasks[] = {"obstacle2d", "obstacle2d-forbidden", "pivoting-sim", "pivoting-hw"};
constexpr const char* kTrainingSets[] = {"pi_i", "pi_es", "pi_el"};
constexpr const char* kMethods[] = {"bt-sac", "bt-sac-episode", "sac", "bt-bo"};
// The method whose runs have their own budget (bo.evaluations_per_context) and order (cycle).
constexpr const char* kBoMethod = "bt-bo";
constexpr const char* kValidationSet = kValidationTrainingSet;

// Collects the first syntax error with its position.
class FirstError : public google::protobuf::io::ErrorCollector {
 public:
  explicit FirstError(std::string_view source) : source_(source) {}
  void AddError(int line, google::protobuf::io::ColumnNumber column, const std::string& message) override {
    if (!message_.empty()) return;
    message_ = source_ + ":" + std::to_string(line + 1) + ":" + std::to_string(column + 1) + ": " + message;
  }
  const std::string& message() const { return message_; }

 private:
  std::string source_;
  std::string message_;
};

std::string Num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

std::string Allowed(const char* const* names, size_t n) {
  std::string out;
  for (size_t i = 0; i < n; ++i) out += (i > 0 ? ", " : "") + std::string(names[i]);
  return out;
}

template <size_t N>
bool OneOf(const std::string& v, const char* const (&names)[N]) {
  for (const char* n : names) {
    if (v == n) return true;
  }
  return false;
}

Status Bad(const std::string& field, const std::string& message) {
  return InvalidArgumentError(field + ": " + message);
}

// "<field>: <v> is out of range; allowed <lo>..<hi>" for integers.
Status IntIn(const std::string& field, int64_t v, int64_t lo, int64_t hi) {
  if (v >= lo && v <= hi) return Status::Ok();
  return Bad(field, std::to_string(v) + " is out of range; allowed " + std::to_string(lo) + ".." +
                        std::to_string(hi));
}

// Reals in an interval; `lo_open` / `hi_open` exclude the ends. NaN is always out.
Status RealIn(const std::string& field, double v, double lo, bool lo_open, double hi, bool hi_open) {
  const bool above = lo_open ? v > lo : v >= lo;
  const bool below = hi_open ? v < hi : v <= hi;
  if (above && below && std::isfinite(v)) return Status::Ok();
  const std::string hi_text = std::isinf(hi) ? "inf" : Num(hi);
  return Bad(field, Num(v) + " is out of range; allowed " + (lo_open ? "(" : "[") + Num(lo) + ", " +
                        hi_text + (hi_open ? ")" : "]"));
}

template <typename List>
Status DistinctInts(const std::string& field, const List& values, int64_t lo, int64_t hi) {
  std::set<int64_t> seen;
  for (int i = 0; i < values.size(); ++i) {
    const std::string f = field + "[" + std::to_string(i) + "]";
    BTRL_RETURN_IF_ERROR(IntIn(f, values[i], lo, hi));
    if (!seen.insert(values[i]).second) return Bad(f, std::to_string(values[i]) + " is listed twice");
  }
  return Status::Ok();
}

Status ValidateSac(const SacConfig& s) {
  BTRL_RETURN_IF_ERROR(RealIn("sac.learning_rate", s.learning_rate(), 0, true, 1, false));
  BTRL_RETURN_IF_ERROR(IntIn("sac.buffer_size", s.buffer_size(), 1, 1000000000));
  BTRL_RETURN_IF_ERROR(IntIn("sac.batch_size", s.batch_size(), 1, 1 << 20));
  if (s.batch_size() > s.buffer_size()) {
    return Bad("sac.batch_size", std::to_string(s.batch_size()) + " exceeds sac.buffer_size " +
                                     std::to_string(s.buffer_size()));
  }
  BTRL_RETURN_IF_ERROR(IntIn("sac.learning_starts", s.learning_starts(), 0, 1000000000));
  BTRL_RETURN_IF_ERROR(RealIn("sac.tau", s.tau(), 0, true, 1, false));
  BTRL_RETURN_IF_ERROR(RealIn("sac.gamma", s.gamma(), 0, false, 1, false));
  BTRL_RETURN_IF_ERROR(IntIn("sac.gradient_steps", s.gradient_steps(), 1, 1000));
  for (int i = 0; i < s.hidden_size(); ++i) {
    BTRL_RETURN_IF_ERROR(IntIn("sac.hidden[" + std::to_string(i) + "]", s.hidden(i), 1, 4096));
  }
  if (s.has_reward_scale()) {
    BTRL_RETURN_IF_ERROR(RealIn("sac.reward_scale", s.reward_scale(), 0, true, HUGE_VAL, true));
  }
  return Status::Ok();
}

// Whether every listed method is bt-bo: then the SAC-only fields have no run to apply to.
bool OnlyBo(const SweepConfig& c) {
  if (c.methods_size() == 0) return false;
  for (const std::string& m : c.methods()) {
    if (m != kBoMethod) return false;
  }
  return true;
}

}  // namespace

StatusOr<SweepConfig> ParseSweepConfig(std::string_view text, std::string_view source) {
  SweepConfig c;
  FirstError errors(source);
  google::protobuf::TextFormat::Parser parser;
  parser.RecordErrorsTo(&errors);
  // ParseFromString takes a const std::string& (protobuf 3.21).
  if (!parser.ParseFromString(std::string(text), &c)) {
    return InvalidArgumentError(errors.message().empty() ? std::string(source) + ": malformed sweep config"
                                                         : errors.message());
  }
  return c;
}

SweepConfig WithDefaults(SweepConfig c) {
  if (!c.has_num_seeds()) c.set_num_seeds(10);
  if (!c.has_base_seed()) c.set_base_seed(0);
  // A bt-bo-only sweep has no SAC runs: its length is bo.evaluations_per_context and its runs cycle.
  const bool only_bo = OnlyBo(c);
  if (!c.has_episodes() && !only_bo) c.set_episodes(2000);
  if (c.num_actions_size() == 0) c.add_num_actions(3);
  if (!c.has_checkpoint_every()) c.set_checkpoint_every(100);
  if (!c.has_context_order()) c.set_context_order(only_bo ? "cycle" : "uniform");
  if (!c.has_max_policy_lag()) c.set_max_policy_lag(0);
  EvaluationConfig* e = c.mutable_evaluation();
  if (!e->has_eval_every()) e->set_eval_every(20);
  if (!e->has_num_validation()) e->set_num_validation(20);
  if (!e->has_validation_seed()) e->set_validation_seed(20250520);
  SacConfig* s = c.mutable_sac();
  if (!s->has_learning_rate()) s->set_learning_rate(3e-4);
  if (!s->has_batch_size()) s->set_batch_size(256);
  if (!s->has_buffer_size()) s->set_buffer_size(1000000);
  if (!s->has_learning_starts()) s->set_learning_starts(100);
  if (!s->has_tau()) s->set_tau(0.005);
  if (!s->has_gamma()) s->set_gamma(0.99);
  if (!s->has_gradient_steps()) s->set_gradient_steps(1);
  if (s->hidden_size() == 0) {
    s->add_hidden(256);
    s->add_hidden(256);
  }
  BoConfig* b = c.mutable_bo();
  if (!b->has_evaluations_per_context()) b->set_evaluations_per_context(200);
  if (!b->has_initial_points()) b->set_initial_points(10);
  return c;
}

Status ValidateSweepConfig(const SweepConfig& raw) {
  const SweepConfig c = WithDefaults(raw);
  const std::string tasks = Allowed(kTasks, std::size(kTasks));
  const std::string methods = Allowed(kMethods, std::size(kMethods));
  if (c.task().empty()) return Bad("task", "required; allowed: " + tasks);
  if (!OneOf(c.task(), kTasks)) return Bad("task", "'" + c.task() + "' is not a task; allowed: " + tasks);
  if (c.methods_size() == 0) return Bad("methods", "required: one or more of " + methods);
  std::set<std::string> seen;
  bool flat_sac = false, bo = false, sac_methods = false;
  for (int i = 0; i < c.methods_size(); ++i) {
    const std::string f = "methods[" + std::to_string(i) + "]";
    const std::string& m = c.methods(i);
    if (!OneOf(m, kMethods)) return Bad(f, "'" + m + "' is not a method; allowed: " + methods);
    if (!seen.insert(m).second) return Bad(f, "'" + m + "' is listed twice");
    (m == kBoMethod ? bo : sac_methods) = true;
    if (m == "sac") {
      flat_sac = true;
      if (c.task() != "obstacle2d") {
        return Bad(f, "'sac' (flat SAC) only runs on task obstacle2d, not " + c.task());
      }
    }
  }
  if (c.num_contexts_size() == 0) return Bad("num_contexts", "required: training-set sizes in 1..1000");
  BTRL_RETURN_IF_ERROR(DistinctInts("num_contexts", c.num_contexts(), 1, 1000));
  BTRL_RETURN_IF_ERROR(IntIn("num_seeds", c.num_seeds(), 1, 1000));
  BTRL_RETURN_IF_ERROR(IntIn("base_seed", c.base_seed(), 0, int64_t{1} << 62));
  if (sac_methods) BTRL_RETURN_IF_ERROR(IntIn("episodes", c.episodes(), 1, 10000000));
  BTRL_RETURN_IF_ERROR(DistinctInts("num_actions", c.num_actions(), 3, 6));
  if (c.has_flat_time_limit()) {
    if (c.flat_time_limit() != kFlatTimeLimitBootstrap && c.flat_time_limit() != kFlatTimeLimitObserved) {
      return Bad("flat_time_limit", "'" + c.flat_time_limit() + "' is not a time limit; allowed: " +
                                        kFlatTimeLimitBootstrap + ", " + kFlatTimeLimitObserved);
    }
    if (!flat_sac) return Bad("flat_time_limit", "only method 'sac' (flat SAC) has a time limit to treat");
  }
  if (c.has_flat_action_bound()) {
    BTRL_RETURN_IF_ERROR(RealIn("flat_action_bound", c.flat_action_bound(), 0, true, 0.5, false));
    if (!flat_sac) return Bad("flat_action_bound", "only method 'sac' (flat SAC) takes a flat action");
  }
  if (c.observe_budget()) {
    if (c.task() != "obstacle2d" && c.task() != "obstacle2d-forbidden") {
      return Bad("observe_budget", "only the obstacle2d tasks have a way-point budget to observe, not " + c.task());
    }
    if (!seen.contains("bt-sac")) {
      return Bad("observe_budget", "only method 'bt-sac' (step-based) observes a state; add it to methods or drop the field");
    }
  }
  if (c.num_actions_size() > 1 && flat_sac) {
    return Bad("num_actions", "flat SAC (method 'sac') has no K: list a single value with it");
  }
  if (c.num_actions_size() > 1 && !c.tree_file().empty()) {
    return Bad("num_actions", "a tree_file fixes K: list a single value with it");
  }
  BTRL_RETURN_IF_ERROR(IntIn("checkpoint_every", c.checkpoint_every(), 1, 10000000));
  if (c.context_order() != "uniform" && c.context_order() != "cycle") {
    return Bad("context_order", "'" + c.context_order() + "' is not an order; allowed: uniform, cycle");
  }
  BTRL_RETURN_IF_ERROR(IntIn("max_policy_lag", c.max_policy_lag(), 0, 1000));
  BTRL_RETURN_IF_ERROR(IntIn("bo.evaluations_per_context", c.bo().evaluations_per_context(), 1, 1000000));
  BTRL_RETURN_IF_ERROR(IntIn("bo.initial_points", c.bo().initial_points(), 2, 1000));
  if (bo && !sac_methods) {
    // Fields only the SAC methods read would be silently ignored: say so instead. (WithDefaults
    // sets neither episodes nor an order other than cycle here, so a defaulted config passes.)
    if (c.has_episodes()) {
      return Bad("episodes", "bt-bo runs bo.evaluations_per_context episodes per training context (200 by "
                             "default; episodes = that x num_contexts): set bo.evaluations_per_context instead");
    }
    if (c.context_order() != "cycle") {
      return Bad("context_order", "'" + c.context_order() + "': bt-bo evaluates its training contexts in turn "
                                  "(cycle); leave context_order out or set it to cycle");
    }
    if (c.max_policy_lag() != 0) {
      return Bad("max_policy_lag", "bt-bo takes no gradient steps; leave max_policy_lag out or set it to 0");
    }
  }
  const bool pivoting = c.task() == "pivoting-sim" || c.task() == "pivoting-hw";
  if (pivoting) {
    if (c.has_training_set() && !OneOf(c.training_set(), kTrainingSets)) {
      return Bad("training_set", "'" + c.training_set() + "' is not a training set; allowed: " +
                                     Allowed(kTrainingSets, std::size(kTrainingSets)));
    }
    if (c.num_contexts_size() != 1 || c.num_contexts(0) != 4) {
      return Bad("num_contexts", c.task() + " trains on a named set of 4 boxes (training_set): list [4]");
    }
    if (c.num_actions_size() != 1 || c.num_actions(0) != 3) {
      return Bad("num_actions", c.task() + " has K = 3 parameterized motions: list [3] or leave it out");
    }
  } else if (c.has_training_set()) {
    if (c.training_set() != kValidationSet) {
      return Bad("training_set", "'" + c.training_set() + "': " + c.task() +
                                     " samples its training contexts; it has no named training set (only '" +
                                     kValidationSet + "': train on the validation contexts)");
    }
  }
  const EvaluationConfig& e = c.evaluation();
  BTRL_RETURN_IF_ERROR(IntIn("evaluation.num_validation", e.num_validation(), 1, 1000));
  if (c.training_set() == kValidationSet &&
      (c.num_contexts_size() != 1 || c.num_contexts(0) != e.num_validation())) {
    return Bad("num_contexts", "training_set 'validation' trains on the " + std::to_string(e.num_validation()) +
                                   " validation contexts (evaluation.num_validation): list [" +
                                   std::to_string(e.num_validation()) + "]");
  }
  if (sac_methods && (e.eval_every() < 0 || e.eval_every() > c.episodes())) {
    return Bad("evaluation.eval_every", std::to_string(e.eval_every()) +
                                            " is out of range; allowed 0 (no learning curve) or 1.." +
                                            std::to_string(c.episodes()) + " (episodes)");
  }
  if (bo) {
    const int smallest = *std::min_element(c.num_contexts().begin(), c.num_contexts().end());
    const int64_t shortest = int64_t{c.bo().evaluations_per_context()} * smallest;
    if (e.eval_every() < 0 || e.eval_every() > shortest) {
      return Bad("evaluation.eval_every", std::to_string(e.eval_every()) +
                                              " is out of range; allowed 0 (no learning curve) or 1.." +
                                              std::to_string(shortest) +
                                              " (the shortest bt-bo run: bo.evaluations_per_context x " +
                                              std::to_string(smallest) + " contexts)");
    }
    if (int64_t{c.bo().evaluations_per_context()} *
            *std::max_element(c.num_contexts().begin(), c.num_contexts().end()) > 10000000) {
      return Bad("bo.evaluations_per_context", "times the largest num_contexts exceeds 10000000 episodes");
    }
  }
  return ValidateSac(c.sac());
}

StatusOr<LoadedSweepConfig> SweepConfigFromText(std::string text, std::string source) {
  BTRL_ASSIGN_OR_RETURN(SweepConfig c, ParseSweepConfig(text, source));
  if (Status s = ValidateSweepConfig(c); !s.ok()) return s.WithContext(source);
  return LoadedSweepConfig{WithDefaults(std::move(c)), std::move(text), std::move(source)};
}

StatusOr<LoadedSweepConfig> LoadSweepConfig(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return NotFoundError(path + ": cannot read the sweep config");
  std::ostringstream os;
  os << in.rdbuf();
  return SweepConfigFromText(os.str(), path);
}

std::string ToText(const SweepConfig& c) {
  google::protobuf::TextFormat::Printer printer;
  printer.SetUseShortRepeatedPrimitives(true);
  std::string out;
  printer.PrintToString(c, &out);
  return out;
}

}  // namespace btrl::config
