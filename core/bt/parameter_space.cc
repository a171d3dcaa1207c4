#include "core/bt/parameter_space.h"

#include <algorithm>

#include "core/common/logging.h"

namespace btrl::bt {

ParameterSpace::ParameterSpace(std::vector<ParameterizedAction> actions)
    : actions_(std::move(actions)) {
  offsets_.reserve(actions_.size());
  for (size_t i = 0; i < actions_.size(); ++i) {
    BTRL_CHECK_EQ(actions_[i].index, static_cast<int>(i) + 1) << "actions must be numbered 1..n";
    const int m = static_cast<int>(actions_[i].components.size());
    offsets_.push_back(total_components_);
    total_components_ += m;
    max_components_ = std::max(max_components_, m);
  }
}

const ParameterizedAction* ParameterSpace::Find(int index) const {
  if (index < 1 || index > size()) return nullptr;
  return &actions_[index - 1];
}

int ParameterSpace::offset(int index) const {
  BTRL_CHECK(index >= 1 && index <= size()) << "no parameterized action " << index;
  return offsets_[index - 1];
}

std::vector<std::string> ParameterSpace::ComponentNames() const {
  std::vector<std::string> names;
  names.reserve(total_components_);
  for (const ParameterizedAction& a : actions_) {
    for (const ParamComponent& c : a.components) {
      names.push_back(std::to_string(a.index) + "." + c.name);
    }
  }
  return names;
}

}  // namespace btrl::bt
