#include "estimators/initial_matrix.hpp"

#include "estimators/matrix_param.hpp"

#include <random>

namespace softservo::estimators {

const SettingsSpec<InitialMatrixSettings>& InitialMatrixSettings::spec() {
  using S = InitialMatrixSettings;
  static const auto spec = [] {
    SettingsSpec<S> s;
    s.field("initial", &S::initial)
        .def("identity")
        .one_of({"identity", "given", "random"})
        .doc(
            "initial matrix Â(0): init_scale·I, the `matrix` parameter (a priori knowledge, B2), "
            "or uniform random entries in [-init_scale, init_scale] from the task seed (B1)");
    s.field("matrix", &S::matrix)
        .unit("η unit / x unit")
        .doc("Â(0) when initial = \"given\": m rows (feature values) of n numbers (robot coordinates), row-major");
    s.field("init_scale", &S::init_scale)
        .def(1.0)
        .above(0.0)
        .unit("η unit / x unit")
        .doc("scale of the identity or random initial matrix");
    return s;
  }();
  return spec;
}

Matrix initial_matrix(const InitialMatrixSettings& s, int m, int n, std::uint64_t seed, std::uint64_t stream_tag) {
  if (s.given()) {
    if (!s.matrix) throw ConfigError("matrix", "initial = \"given\" needs `matrix` (m rows of n numbers)");
    return matrix_from_rows(*s.matrix, m, n, "matrix");
  }
  if (s.initial == "random") {
    // the task seed mixed with a fixed tag, so two components with the same
    // seed do not draw the same numbers
    std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + stream_tag);
    std::uniform_real_distribution<double> uniform(-s.init_scale, s.init_scale);
    Matrix A(m, n);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < n; ++j) A(i, j) = uniform(rng);
    return A;
  }
  return s.init_scale * Matrix::Identity(m, n);  // m > n: the first n rows of I
}

}  // namespace softservo::estimators
