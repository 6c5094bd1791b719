// Parameters shared by the control laws, declared once so every law
// documents them the same way in `softservo inspect`.
#pragma once

#include <softservo/linalg.hpp>
#include <softservo/settings.hpp>
#include <softservo/types.hpp>

namespace softservo::controllers {

// The limits every law has: a law's settings include() them last.
struct LawLimits {
  PerCoordinate max_velocity;  // |u_i| limit, one for all or one per robot coordinate (n); 0 = none
  double max_condition = 1e4;  // RobustSolver's condition threshold
  static const SettingsSpec<LawLimits>& spec();
};

}  // namespace softservo::controllers
