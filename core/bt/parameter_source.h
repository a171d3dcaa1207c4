// ParameterSource: where a parameterized Action Node's learnable values come from when it starts
// (the upper-level policy pi_up in btrl; a fixed vector in BT-BO and tests).
//
// The engine calls SelectParameters when a parameterized action starts from idle, before its
// OnStart()/Run(). It then checks every value is finite, clips it to [lo, hi] and writes it into
// the node's learnable ports. A non-OK status or a NaN/inf value fails the tick (see
// TreeInstance::Tick).
//
// Thread safety: called from the thread that ticks the instance; an implementation shared between
// instances on several threads must synchronise itself.
#pragma once

#include <span>

#include "core/bt/parameter_space.h"
#include "core/common/status.h"

namespace btrl::bt {

class ParameterSource {
 public:
  virtual ~ParameterSource();

  // Fills theta (theta.size() == an.components.size(), in component order). Entries start as NaN,
  // so a component left unwritten is caught.
  virtual Status SelectParameters(const ParameterizedAction& an, std::span<double> theta) = 0;
};

}  // namespace btrl::bt
