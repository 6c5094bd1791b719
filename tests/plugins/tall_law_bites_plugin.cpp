// Control laws that are right at m = n and each wrong in one way at m > n
// (more feature values than robot axes): conformance must fail each on
// exactly the tall check named after it (tests/conformance/test_bites.cpp).
//
//   broken_tall_slow       u = −λ Â⁺ Δη with λ 1000 × too small at m > n: tall-converges
//   broken_tall_energy     the passivity law with the force not projected,
//                          ṗ = −∇U − C p: H can grow at m > n: tall-passive
//   broken_tall_unlimited  applies max_velocity only at m = n: tall-velocity-limit
//   broken_tall_normal     at m > n, u from the normal equations with a raw
//                          inverse of ÂᵀÂ: non-finite on a rank-deficient Â: tall-near-singular
#include <softservo/linalg.hpp>
#include <softservo/plugin.hpp>
#include <softservo/settings.hpp>

#include <Eigen/LU>

namespace {

using namespace softservo;

enum class TallDefect { Slow, Energy, Unlimited, Normal };

struct TallLawSettings {
  PerCoordinate max_velocity;
  static const SettingsSpec<TallLawSettings>& spec() {
    static const auto spec = [] {
      SettingsSpec<TallLawSettings> s;
      s.field("max_velocity", &TallLawSettings::max_velocity)
          .def(Doubles{0.0})
          .per_robot_coordinate()
          .at_least(0.0)
          .unit("x unit/s")
          .doc("velocity limit per robot axis, u scaled uniformly above it; 0 = none");
      return s;
    }();
    return spec;
  }
};

template <TallDefect Defect>
class TallLaw final : public Controller {
 public:
  explicit TallLaw(const Context& ctx) : n_(std::max(ctx.robot_coordinates(), 1)) {
    const Vector v = ctx.params.as<TallLawSettings>().max_velocity.expand(n_, "max_velocity");
    limit_ = Vector::Constant(n_, std::numeric_limits<double>::infinity());
    for (int j = 0; j < n_; ++j)
      if (v(j) > 0) limit_(j) = v(j);
  }
  void reset(int m) override {
    m_ = m;
    solver_.resize(m, n_);
    y_ = grad_ = p_ = Vector::Zero(m);
  }
  void update(const ControlInput& in, ControlOutput& out) override {
    const bool tall = m_ != n_;
    if (Defect == TallDefect::Energy) {
      energy_law(in, out, tall);
    } else if (Defect == TallDefect::Normal && tall) {
      // The defect: the textbook formula, with nothing to catch a singular ÂᵀÂ.
      const Matrix normal = in.jacobian.transpose() * in.jacobian;
      out.u = normal.inverse() * (in.jacobian.transpose() * (-1.0 * in.error));
      out.near_singular = false;
      out.p.setZero();
      out.energy = 0.5 * in.error.squaredNorm();
    } else {
      y_ = -(Defect == TallDefect::Slow && tall ? 1e-3 : 1.0) * in.error;
      out.near_singular = solver_.solve(in.jacobian, y_, out.u);
      out.p.setZero();
      out.energy = 0.5 * in.error.squaredNorm();
    }
    if (Defect != TallDefect::Unlimited || !tall) scale_into_limits(out.u, limit_);
  }

 private:
  // ṗ = −∇U − C p with ∇U = sat(slope Δη): right at m = n (P = I), but at
  // m > n the force needs P = Â Â⁺ in front of it.
  void energy_law(const ControlInput& in, ControlOutput& out, bool /*tall*/) {
    constexpr double kDamping = 5.0, kSlope = 3.0, kLimit = 4.0;
    out.p = p_;
    out.energy = 0.5 * p_.squaredNorm();
    for (int i = 0; i < m_; ++i) {
      const double e = in.error(i), g = std::clamp(kSlope * e, -kLimit, kLimit);
      grad_(i) = g;
      out.energy +=
          std::abs(kSlope * e) <= kLimit ? 0.5 * kSlope * e * e : kLimit * std::abs(e) - kLimit * kLimit / (2 * kSlope);
    }
    p_ = (p_ - in.dt * grad_) / (1.0 + in.dt * kDamping);
    out.near_singular = solver_.solve(in.jacobian, p_, out.u);
    const double kappa = scale_into_limits(out.u, limit_);
    if (kappa < 1.0) p_ *= kappa;
  }

  int n_, m_ = 0;
  Vector limit_;
  RobustSolver solver_;
  Vector y_, grad_, p_;
};

template <TallDefect D>
ComponentInfo law(const char* name, const char* what, std::vector<std::string> traits = {}) {
  ComponentInfo info = describe<TallLaw<D>>(name, "1.0.0", what, TallLawSettings::spec());
  info.traits = std::move(traits);
  return info;
}

}  // namespace

SOFTSERVO_PLUGIN(tall_law_bites_plugin,
                 law<TallDefect::Slow>("broken_tall_slow", "IBVS law 1000 times too slow at m > n"),
                 law<TallDefect::Energy>("broken_tall_energy", "passivity law with an unprojected force at m > n",
                                         {"passive"}),
                 law<TallDefect::Unlimited>("broken_tall_unlimited", "IBVS law that ignores max_velocity at m > n"),
                 law<TallDefect::Normal>("broken_tall_normal", "IBVS law by raw normal equations at m > n"))
