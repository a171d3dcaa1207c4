// Out-of-line destructors anchor the hook interfaces' vtables in btrl_bt.
#include "core/bt/action_observer.h"
#include "core/bt/status_observer.h"
#include "core/bt/parameter_source.h"

namespace btrl::bt {

ParameterSource::~ParameterSource() = default;
ActionObserver::~ActionObserver() = default;
StatusObserver::~StatusObserver() = default;

}  // namespace btrl::bt
