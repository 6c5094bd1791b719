// Estimators that are right at m = n and each wrong in one way at m > n
// (more feature values than robot axes): conformance must fail each on
// exactly the tall check named after it (tests/conformance/test_bites.cpp).
//
//   broken_tall_stuck     never updates Â unless it is square: tall-converges
//   broken_tall_unguarded drops its finiteness guard at m > n: tall-finite
//   broken_tall_explorer  explores with a u sized by m, not n: tall-exploring
//
// Each is the bounded Broyden rule of the estimator skeleton otherwise.
#include <softservo/plugin.hpp>

#include <cmath>

namespace {

using namespace softservo;

enum class TallDefect { Stuck, Unguarded, Explorer };

template <TallDefect Defect>
class TallEstimator final : public Estimator {
 public:
  explicit TallEstimator(const Context& ctx) : m_(ctx.task_dim), n_(ctx.robot_coordinates()) {
    if (m_ < 1) throw ConfigError("", "needs the task dimension");
    A_ = Matrix::Identity(m_, n_);
    innovation_ = Vector::Zero(m_);
  }
  void reset(VectorCRef, VectorCRef) override {
    A_ = Matrix::Identity(m_, n_);
    t_ = 0.0;
  }
  void update(const EstimatorInput& in) override {
    t_ = in.t;
    const bool tall = m_ != n_;
    if (Defect == TallDefect::Stuck && tall) return;  // the defect
    const bool guard = !(Defect == TallDefect::Unguarded && tall);
    if (guard && (!in.deta.allFinite() || !in.dx.allFinite())) return;
    const double n2 = in.dx.squaredNorm();
    if (guard && (!(n2 > 1e-10) || !std::isfinite(n2))) return;
    if (!(n2 > 0.0)) return;
    innovation_ = in.deta;
    innovation_.noalias() -= A_ * in.dx;
    const double scale = innovation_.norm() / std::sqrt(n2);
    const double cap = 0.1 * std::max(A_.norm(), 1.0);
    const double k = kGain * (guard ? std::min(1.0, cap / std::max(kGain * scale, 1e-300)) : 1.0);
    innovation_ *= k / n2;
    A_.noalias() += innovation_ * in.dx.transpose();
  }
  const Matrix& jacobian() const override { return A_; }
  bool exploring(VectorRef u) override {
    if (Defect != TallDefect::Explorer || t_ > 1.0) return false;
    // The defect: one entry per feature value, where u has one per robot axis.
    for (int i = 0; i < m_; ++i) u.data()[i] = 0.001 * std::cos(2 * M_PI * (1 + 0.5 * i) * t_);
    return true;
  }

 private:
  static constexpr double kGain = 0.05;
  int m_, n_;
  Matrix A_;
  Vector innovation_;
  double t_ = 0.0;
};

}  // namespace

SOFTSERVO_PLUGIN(
    tall_estimator_bites_plugin,
    softservo::describe<TallEstimator<TallDefect::Stuck>>("broken_tall_stuck", "1.0.0",
                                                          "Broyden that never updates a non-square Â", {}),
    softservo::describe<TallEstimator<TallDefect::Unguarded>>("broken_tall_unguarded", "1.0.0",
                                                              "Broyden without its finiteness guard at m > n", {}),
    softservo::describe<TallEstimator<TallDefect::Explorer>>("broken_tall_explorer", "1.0.0",
                                                             "Broyden that explores with m entries of u", {}))
