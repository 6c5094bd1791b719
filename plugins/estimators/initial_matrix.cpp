#include "estimators/initial_matrix.hpp"

#include "estimators/matrix_param.hpp"

#include <random>

namespace softservo::estimators {

std::vector<ParamSpec> initial_matrix_params() {
  return {
      ParamSpec::text("initial").def("identity").one_of({"identity", "given", "random"})
          .doc("initial matrix Â(0): init_scale·I, the `matrix` parameter (a priori knowledge, B2), "
               "or uniform random entries in [-init_scale, init_scale] from the task seed (B1)"),
      ParamSpec::matrix("matrix").optional().unit("η unit / x unit")
          .doc("Â(0) when initial = \"given\": m rows of m numbers, row-major"),
      ParamSpec::number("init_scale").def(1.0).above(0.0).unit("η unit / x unit")
          .doc("scale of the identity or random initial matrix"),
  };
}

Matrix initial_matrix(const Params& p, int m, std::uint64_t seed, std::uint64_t stream_tag) {
  const auto& initial = p.get_string("initial");
  const double scale = p.get_double("init_scale");
  if (initial == "given") {
    if (!p.has("matrix")) throw ConfigError("matrix", "initial = \"given\" needs `matrix` (m rows of m numbers)");
    return matrix_from_rows(p.get_matrix("matrix"), m, m, "matrix");
  }
  if (initial == "random") {
    // the task seed mixed with a fixed tag, so two components with the same
    // seed do not draw the same numbers
    std::mt19937_64 rng(seed * 0x9E3779B97F4A7C15ull + stream_tag);
    std::uniform_real_distribution<double> uniform(-scale, scale);
    Matrix A(m, m);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < m; ++j) A(i, j) = uniform(rng);
    return A;
  }
  return scale * Matrix::Identity(m, m);
}

bool initial_matrix_given(const Params& p) { return p.get_string("initial") == "given"; }

}  // namespace softservo::estimators
