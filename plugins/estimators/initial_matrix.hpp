// The initial estimate Â(0) shared by the online estimators (broyden, rls,
// sliding_window): `initial` = "identity" (init_scale·I), "given" (`matrix`,
// a priori knowledge: the paper's B2 with a previous run's Â) or "random"
// (entries uniform in [−init_scale, init_scale] from the task seed: B1).
#pragma once

#include <softservo/settings.hpp>
#include <softservo/types.hpp>

#include <cstdint>
#include <optional>
#include <string>

namespace softservo::estimators {

// The parameters `initial`, `matrix`, `init_scale`.
struct InitialMatrixSettings {
  std::string initial;
  std::optional<Rows> matrix;
  double init_scale = 1.0;
  static const SettingsSpec<InitialMatrixSettings>& spec();

  // True when `initial` = "given": Â(0) carries the task's scale.
  bool given() const { return initial == "given"; }
};

// Â(0), m × n (feature values × robot coordinates); throws ConfigError on a missing or
// mis-shaped `matrix`. `stream_tag` separates the random streams of
// different estimators that share a seed.
Matrix initial_matrix(const InitialMatrixSettings& s, int m, int n, std::uint64_t seed,
                      std::uint64_t stream_tag = 0xB7D0'1DE5ull);

}  // namespace softservo::estimators
