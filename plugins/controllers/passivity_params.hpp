// The parameters of the passivity-based laws, declared once: their names,
// defaults and meanings are documented in docs/methods.md.
#pragma once

#include "controllers/law_params.hpp"

#include <softservo/settings.hpp>

namespace softservo::controllers {

struct PassivitySettings {
  PerCoordinate damping;  // C of eq. (11)
  double iss_gain = 0;    // c of eq. (17); declared only by the robust law (0 = the plain law)
  double slope = 3.0;     // of sat(slope·Δη), eq. (29)
  PerCoordinate limit;    // r of eq. (29)
  LawLimits limits;       // max_velocity, max_condition
  // damping, [iss_gain when with_iss_gain], slope, limit, max_velocity, max_condition.
  static const SettingsSpec<PassivitySettings>& spec(bool with_iss_gain);
};

}  // namespace softservo::controllers
