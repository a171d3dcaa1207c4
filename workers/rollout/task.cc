#include "workers/rollout/task.h"

#include "core/common/logging.h"

namespace btrl::rollout {

void TaskRegistry::Register(const std::string& name, TaskFactory factory) {
  BTRL_CHECK(factories_.emplace(name, std::move(factory)).second) << "task " << name << " registered twice";
}

StatusOr<std::unique_ptr<Task>> TaskRegistry::Make(const TaskOptions& options) const {
  auto it = factories_.find(options.name);
  if (it == factories_.end()) {
    std::string known;
    for (const auto& [n, f] : factories_) known += (known.empty() ? "" : ", ") + n;
    return InvalidArgumentError("unknown task '" + options.name + "' (known: " + known + ")");
  }
  return it->second(options);
}

std::vector<std::string> TaskRegistry::names() const {
  std::vector<std::string> out;
  for (const auto& [n, f] : factories_) out.push_back(n);
  return out;
}

}  // namespace btrl::rollout
