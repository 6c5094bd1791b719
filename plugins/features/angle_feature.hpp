// Feature `angle` — the paper's eqs. (24)–(25): the angle of the line through
// two points against a reference unit vector i.
//
//   l = (s₁ − s₂)/‖s₁ − s₂‖,   d = s₁ − s₂, r = ‖d‖
//   a = i·d,  c = i × d = i_u d_v − i_v d_u,   φ = atan2(c, a) ∈ (−π, π]
//
//   variant = "arccos": θ = arccos(l·i) ∈ [0, π] (eq. 24), computed as |φ|,
//                       which is the same number but keeps full precision
//                       near 0 and π, where arccos itself is ill-conditioned.
//   variant = "atan2":  θ = φ, signed: positive when l is turned from i
//                       towards +v (clockwise on screen, v points down).
//
//   ∂φ/∂d = (a·(−i_v, i_u) − c·(i_u, i_v)) / r²,  ∂d/∂s₁ = I, ∂d/∂s₂ = −I;
//   for arccos ∂θ/∂s = sign(c)·∂φ/∂s.
//
// Why atan2: arccos folds the two sides of i onto [0, π]; at θ = 0 and θ = π
// it has a kink, where ∂θ/∂s jumps from +g to −g. A task whose line passes
// through (or starts on) the reference direction then sees the sign of its
// Jacobian row flip, which a Broyden estimate cannot follow and which makes
// the control law push the wrong way. The signed variant is smooth there and
// tells the two sides apart; it only wraps at ±π, so choose i roughly along
// the line's expected direction. Use arccos to reproduce the paper exactly,
// with lines that stay strictly on one side of i.
//
// Angle coordinates (softservo/angles.hpp): the atan2 variant declares its
// value an angle of period 2π, so the host takes η − η* the short way round
// when the line crosses ±π (a camera rolled by 170° puts a horizontal line
// there). arccos's [0, π] has no seam and declares none.
//
// Degenerate: coincident points (l undefined): θ = 0, ∂θ/∂s = 0, flagged.
// arccos within 1e-9 rad of its kink: θ exact, the one-sided (c > 0)
// derivative, flagged.
#pragma once

#include <softservo/angles.hpp>
#include <softservo/feature.hpp>
#include <softservo/params.hpp>

#include <cmath>
#include <vector>

namespace softservo::features {

class AngleFeature final : public Feature, public AngleCoordinates {
 public:
  explicit AngleFeature(const Context& ctx);
  static std::vector<ParamSpec> params();

  int dimension() const override { return 1; }
  FeatureStatus eval(VectorCRef s, VectorRef eta, MatrixRef jac) const override;
  std::string unit() const override { return "rad"; }
  double period(int) const noexcept override { return signed_ ? 2.0 * M_PI : 0.0; }

 private:
  bool signed_ = false;
  double iu_ = 1.0, iv_ = 0.0;  // reference unit vector i
};

}  // namespace softservo::features
