// The little JSON btrl writes itself: number lists (contexts.values_json, runs.seeds_json
// helpers, evaluations.context_json) with shortest round-trip doubles, and string escaping for
// the JSON output of `btrl query`. Not a general JSON parser.
//
// Thread safety: pure functions.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/common/status.h"

namespace btrl::storage::internal {

// The shortest decimal text that parses back to exactly v ("0.2", "1e-07", "1234.5"); v finite.
std::string FormatDouble(double v);

// "[0.2,0.1,0.4]". Non-finite values are refused (JSON has no NaN), naming `what`.
StatusOr<std::string> NumberListJson(const std::vector<double>& values, std::string_view what);
// Parses what NumberListJson wrote (and any flat JSON array of numbers, blanks allowed).
StatusOr<std::vector<double>> ParseNumberListJson(std::string_view text);

// Appends s as a quoted JSON string.
void AppendJsonString(std::string* out, std::string_view s);

}  // namespace btrl::storage::internal
