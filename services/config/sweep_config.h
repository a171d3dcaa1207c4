// Sweep configs: parsing the protobuf text files users write (idl/sweep_config.proto), filling in
// the documented defaults, validating every field, and printing the canonical text that is stored
// verbatim with a sweep built from `btrl train` flags.
//
// Errors (kInvalidArgument) say where and what: a syntax error gives "file:line:column: message";
// a bad value names the field and what is allowed ("sac.tau: 0 is out of range; allowed (0, 1]",
// "methods[1]: 'ppo' is not a method; allowed: bt-sac, bt-sac-episode, sac, bt-bo"). The first bad field
// is reported.
//
// Thread safety: pure functions.
#pragma once

#include <string>
#include <string_view>

#include "core/common/status.h"
#include "idl/sweep_config.pb.h"

namespace btrl::config {

// training_set of a task that samples its contexts (obstacle2d): train on the validation contexts.
inline constexpr const char* kValidationTrainingSet = "validation";
// flat_time_limit values: SPEC.md §2.2's bootstrapped truncation (the default), or the budget left
// observed and its end terminal (a departure, docs/results.md "Flat SAC").
inline constexpr const char* kFlatTimeLimitBootstrap = "bootstrap";
inline constexpr const char* kFlatTimeLimitObserved = "observed";

// A config read from text: validated, with defaults applied, and the text it came from.
struct LoadedSweepConfig {
  SweepConfig config;  // every optional field set (sac.reward_scale only if the user set it)
  std::string text;    // verbatim, for sweeps.config_text
  std::string source;  // the file name, or what the text came from
};

// Parses text format only (no defaults, no validation). Unknown fields and repeated singular
// fields are errors. `source` prefixes syntax errors.
StatusOr<SweepConfig> ParseSweepConfig(std::string_view text, std::string_view source);

// `c` with every unset optional field set to its default (see the .proto comments):
// num_seeds 10, base_seed 0, episodes 2000, num_actions [3], checkpoint_every 100,
// context_order uniform (a sweep of bt-bo alone: no episodes, context_order cycle),
// evaluation {eval_every 20, num_validation 20, validation_seed 20250520},
// sac {learning_rate 3e-4, batch_size 256, buffer_size 1000000, learning_starts 100, tau 0.005,
// gamma 0.99, gradient_steps 1, hidden [256, 256]}, bo {evaluations_per_context 200,
// initial_points 10}. sac.reward_scale stays unset, meaning the task's own (obstacle2d: 0.01).
SweepConfig WithDefaults(SweepConfig c);

// Validates WithDefaults(c): required fields (task, methods, num_contexts), value ranges and the
// rules between fields (flat SAC only on obstacle2d and with one K, batch_size <= buffer_size;
// training_set 'validation' only on sampling tasks and with num_contexts [num_validation]; a
// bt-bo-only sweep refuses the SAC-only fields episodes, context_order other than cycle and
// max_policy_lag > 0, since its runs would ignore them).
Status ValidateSweepConfig(const SweepConfig& c);

// Parse + validate + defaults. `source` names the text in errors.
StatusOr<LoadedSweepConfig> SweepConfigFromText(std::string text, std::string source);
// The same for a file; errors start with the path.
StatusOr<LoadedSweepConfig> LoadSweepConfig(const std::string& path);

// The canonical protobuf text of c (fields in number order, short repeated lists), which
// ParseSweepConfig reads back to an equal message.
std::string ToText(const SweepConfig& c);

}  // namespace btrl::config
