#include "core/tasks/outcome.h"

namespace btrl::tasks {

std::string_view OutcomeName(Outcome o) {
  switch (o) {
    case Outcome::kRunning: return "running";
    case Outcome::kSuccess: return "success";
    case Outcome::kCollision: return "collision";
    case Outcome::kForbidden: return "forbidden";
    case Outcome::kTimeout: return "timeout";
    case Outcome::kFailure: return "failure";
  }
  return "unknown";
}

std::optional<Outcome> OutcomeFromName(std::string_view name) {
  for (Outcome o : {Outcome::kRunning, Outcome::kSuccess, Outcome::kCollision, Outcome::kForbidden,
                    Outcome::kTimeout, Outcome::kFailure}) {
    if (OutcomeName(o) == name) return o;
  }
  return std::nullopt;
}

}  // namespace btrl::tasks
