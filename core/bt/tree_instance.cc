#include "core/bt/tree_instance.h"

#include "core/bt/internal/executor.h"

namespace btrl::bt {

TreeInstance::TreeInstance(std::unique_ptr<internal::Executor> executor)
    : executor_(std::move(executor)) {}

TreeInstance::~TreeInstance() = default;

NodeStatus TreeInstance::Tick() { return executor_->TickRoot(); }
void TreeInstance::Halt() { executor_->HaltRoot(); }
void TreeInstance::SetStatusObserver(StatusObserver* observer) {
  executor_->SetStatusObserver(observer);
}
NodeStatus TreeInstance::status() const { return executor_->status(); }
const Status& TreeInstance::error() const { return executor_->error(); }
Blackboard& TreeInstance::blackboard() { return executor_->blackboard(); }
const Blackboard& TreeInstance::blackboard() const { return executor_->blackboard(); }
const Tree& TreeInstance::tree() const { return executor_->tree(); }

}  // namespace btrl::bt
