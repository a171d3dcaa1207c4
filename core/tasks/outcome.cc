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
    case Outcome::kSafetyStop: return "safety_stop";
  }
  return "unknown";
}

std::optional<Outcome> OutcomeFromName(std::string_view name) {
  for (Outcome o : {Outcome::kRunning, Outcome::kSuccess, Outcome::kCollision, Outcome::kForbidden,
                    Outcome::kTimeout, Outcome::kFailure, Outcome::kSafetyStop}) {
    if (OutcomeName(o) == name) return o;
  }
  return std::nullopt;
}

}  // namespace btrl::tasks
