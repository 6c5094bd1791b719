// @NAME@ — a Jacobian estimator: Â ≈ ∂η/∂x, updated every cycle.
// As written: the plain Broyden rule Â ← Â + Γ (δη − Â δx) δxᵀ / (δxᵀ δx),
// skipped when ‖δx‖ is too small to carry information or the input is not
// finite, each correction bounded so noise cannot blow Â up.
#include <softservo/plugin.hpp>    // describe, SOFTSERVO_PLUGIN, the kind interfaces, ParamSpec, ConfigError
#include <softservo/settings.hpp>  // SettingsSpec, PerCoordinate: parameters declared once

#include <algorithm>  // std::min, std::max
#include <cmath>      // std::sqrt, std::isfinite

namespace {

using namespace softservo;

// The parameters, declared once: each name is bound to the member it is
// read into, and the member's type fixes the parameter's type.
struct Settings {
  double gain = 0.05;
  double min_step = 1e-5;

  static const SettingsSpec<Settings>& spec() {
    static const auto spec = [] {
      SettingsSpec<Settings> s;
      s.field("gain", &Settings::gain).def(0.05).range_open_closed(0.0, 1.0).doc("Broyden gain Γ");
      // δx is a step of the robots' coordinates: declare the unit they use
      // (m for a Cartesian hand like the robot skeleton's, rad for joints).
      s.field("min_step", &Settings::min_step).def(1e-5).at_least(0.0).unit("m")
          .doc("no update while ‖δx‖ is below this: a smaller step is sensor noise, whose quotient δη/δx "
               "would grow Â without bound (set it above your x noise)");
      return s;
    }();
    return spec;
  }
};

class @CLASS@ final : public Estimator {
 public:
  explicit @CLASS@(const Context& ctx) : @CLASS@(ctx, ctx.params.as<Settings>()) {}
  // Â is m × n: m feature values (η) by n robot coordinates (x), m ≥ n.
  @CLASS@(const Context& ctx, const Settings& s)
      : m_(ctx.task_dim), n_(ctx.robot_coordinates()), gain_(s.gain), min_step_(s.min_step) {
    if (m_ < 1) throw ConfigError("gain", "@NAME@ needs the task dimension m");
    A_ = Matrix::Identity(m_, n_);
    innovation_ = Vector::Zero(m_);  // scratch for update(): [loop] calls must not allocate
  }
  static std::vector<ParamSpec> params() { return Settings::spec().params(); }

  void reset(VectorCRef /*eta0*/, VectorCRef /*x0*/) override { A_ = Matrix::Identity(m_, n_); }

  // [loop] Must leave Â finite whatever the input.
  void update(const EstimatorInput& in) override {
    if (!in.deta.allFinite() || !in.dx.allFinite()) return;
    const double n2 = in.dx.squaredNorm();
    if (!(n2 > min_step_ * min_step_) || !std::isfinite(n2)) return;
    // innovation = δη − Â δx, without a heap temporary (a product inside a
    // larger expression would allocate one).
    innovation_ = in.deta;
    innovation_.noalias() -= A_ * in.dx;
    // Bound the correction to 10 % of ‖Â‖ (and an absolute floor).
    const double scale = innovation_.norm() / std::sqrt(n2);
    if (!std::isfinite(scale)) return;
    const double cap = 0.1 * std::max(A_.norm(), 1.0);
    const double k = gain_ * std::min(1.0, cap / std::max(gain_ * scale, 1e-300));
    innovation_ *= k / n2;
    A_.noalias() += innovation_ * in.dx.transpose();
  }

  const Matrix& jacobian() const override { return A_; }

 private:
  int m_, n_;
  double gain_, min_step_;
  Matrix A_;
  Vector innovation_;
};

}  // namespace

SOFTSERVO_PLUGIN(@NAME@, softservo::describe<@CLASS@>("@NAME@", "0.1.0", "Broyden estimator (skeleton)",
                                                     @CLASS@::params()))
