// Conformance must fail this feature on `jacobian` only: a Fourier
// descriptor of 3 harmonics (12 values, at least 7 points) whose ∂η/∂s
// comes from a table of 8 points — right at the 7 and 8 points a kit tried
// when it stopped at n0 + 1 and 8, wrong (columns left zero) from 9 points
// on, i.e. at every outline a contour tracker gives.
#include <softservo/plugin.hpp>

#include <algorithm>
#include <cmath>

namespace {

using namespace softservo;

class TruncatedFourierFeature final : public Feature {
 public:
  explicit TruncatedFourierFeature(const Context& ctx) : n_(ctx.feature_points) {
    if (n_ < 7) throw ConfigError("points", "3 harmonics need at least 7 points");
  }
  int dimension() const override { return 12; }
  FeatureStatus eval(VectorCRef s, VectorRef eta, MatrixRef jac) const override {
    eta.setZero();
    jac.setZero();
    for (int k = 1; k <= 3; ++k)
      for (int sign = 0; sign < 2; ++sign) {
        const int row = 4 * (k - 1) + 2 * sign;
        for (int j = 0; j < n_; ++j) {
          const double th = (sign == 0 ? 2.0 : -2.0) * M_PI * ((j * k) % n_) / n_;
          const double c = std::cos(th) / n_, sn = std::sin(th) / n_;
          eta(row) += c * s(2 * j) - sn * s(2 * j + 1);
          eta(row + 1) += -sn * s(2 * j) - c * s(2 * j + 1);
          if (j >= kTablePoints) continue;  // the bug: the table ends at 8 points
          jac(row, 2 * j) = c;
          jac(row, 2 * j + 1) = -sn;
          jac(row + 1, 2 * j) = -sn;
          jac(row + 1, 2 * j + 1) = -c;
        }
      }
    return FeatureStatus::Ok;
  }
  std::string unit() const override { return "px"; }

 private:
  static constexpr int kTablePoints = 8;
  int n_;
};

}  // namespace

SOFTSERVO_PLUGIN(wrong_jacobian_many_points_plugin,
                 softservo::describe<TruncatedFourierFeature>("broken_fourier_table", "1.0.0",
                                                              "Fourier harmonics whose Jacobian covers only 8 points",
                                                              {}))
