// Test doubles for the extension points: a user ControlNode ("TurnTaker": one child per tick, in
// turn), a user DecoratorNode ("Twice": succeeds after its child succeeded twice), and a leaf with
// custom, enum and vector ports ("GoToPose": goal as "x,y", waypoints as "x,y;x,y", mode as the
// scripting enums FAST / SLOW). Used by the fuzz target. Test-only (library btrl_bt_testing).
//
// Thread safety: none; one test, one thread.
#pragma once

#include <string>
#include <string_view>

#include "core/bt/factory.h"
#include "core/bt/port.h"
#include "core/common/status.h"

namespace btrl::bt::testing {

struct Pose {
  double x = 0;
  double y = 0;
};

enum class Mode { kFast = 1, kSlow = 2 };

}  // namespace btrl::bt::testing

namespace btrl::bt {

template <>
struct PortConverter<testing::Pose> {
  static StatusOr<testing::Pose> FromString(std::string_view text);
  static std::string ToString(const testing::Pose& p);
};

}  // namespace btrl::bt

namespace btrl::bt::testing {

// Registers TurnTaker, Twice and GoToPose, and the scripting enums FAST and SLOW.
Status RegisterExtensionFakes(Factory& factory);

}  // namespace btrl::bt::testing
