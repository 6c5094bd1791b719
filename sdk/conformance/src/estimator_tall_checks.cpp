// Estimator checks at m > n (more feature values than robot axes): on
// random m × n plants η = A x the estimate is m × n and converges to A
// under excitation of the n axes (a static estimator keeps its configured
// m × n Â), stays finite through NaN and Inf input, and its exploration
// writes n entries of u, no more. An estimator that refuses m > n at
// construction (with a ConfigError saying why) is not applicable here.
#include "kit.hpp"

#include <cmath>

namespace softservo::conformance::detail {

namespace {

// The configured parameters at m, with every m × m matrix (a sampled
// `matrix` or `degrees`) made m × n: the first n columns of the identity.
Params tall_params(const ComponentInfo& info, int m, int n, const Options& opt) {
  Params p = configured_params(info, m, opt);
  for (const auto& spec : info.params) {
    if (spec.type() != ParamType::Matrix || !p.has(spec.name()) || opt.overrides.count(spec.name())) continue;
    Rows rows(static_cast<std::size_t>(m), std::vector<double>(static_cast<std::size_t>(n), 0.0));
    for (int i = 0; i < std::min(m, n); ++i) rows[static_cast<std::size_t>(i)][static_cast<std::size_t>(i)] = 1.0;
    p.set(spec.name(), rows);
  }
  return p;
}

std::unique_ptr<Estimator> make_tall(const ComponentInfo& info, int m, int n, const Options& opt, std::string& error) {
  return make_as<Estimator>(info, make_context(info, tall_params(info, m, n, opt), m, 0, opt.seed, n), error);
}

// The tall shapes the estimator constructs at; `refused` says why one did not.
std::vector<std::pair<int, int>> accepted_shapes(const ComponentInfo& info, const Options& opt, std::string& refused) {
  std::vector<std::pair<int, int>> out;
  for (const auto& [m, n] : tall_shapes()) {
    std::string error;
    if (make_tall(info, m, n, opt, error))
      out.emplace_back(m, n);
    else if (refused.empty())
      refused = fmt::format("m = {}, n = {}: {}", m, n, error);
  }
  return out;
}

std::string shapes_text(const std::vector<std::pair<int, int>>& shapes) {
  std::string out;
  for (const auto& [m, n] : shapes) out += fmt::format("{}({}, {})", out.empty() ? "" : " ", m, n);
  return out;
}

struct TallRun {
  double final_rel_error = 0.0;
  bool shaped = true, finite = true;
};

// A multi-sine motion of the n axes on η = A x, for `seconds`; cycle
// `poison_cycle` gets a NaN δη and the next an Inf δx (0: none).
TallRun drive_tall(Estimator& est, const Matrix& A, double seconds, std::mt19937_64& rng, int poison_cycle = 0) {
  const int n = static_cast<int>(A.cols());
  std::uniform_real_distribution<double> phase(0.0, 6.283);
  Vector phi(n);
  for (int j = 0; j < n; ++j) phi(j) = phase(rng);
  auto x_at = [&](double t) {
    Vector x(n);
    for (int j = 0; j < n; ++j) x(j) = 0.01 * std::sin(2 * M_PI * (0.4 + 0.27 * j) * t + phi(j));
    return x;
  };
  Vector x_prev = x_at(0), eta_prev = A * x_prev;
  est.reset(eta_prev, x_prev);
  TallRun out;
  for (int k = 1; k <= static_cast<int>(seconds / kDt); ++k) {
    const Vector x = x_at(k * kDt), eta = A * x;
    Vector deta = eta - eta_prev, dx = x - x_prev;
    if (k == poison_cycle) deta(0) = std::nan("");
    if (k == poison_cycle + 1 && poison_cycle > 0) dx(0) = std::numeric_limits<double>::infinity();
    est.update(EstimatorInput{k * kDt, kDt, eta, x, deta, dx});
    const Matrix& Ah = est.jacobian();
    if (Ah.rows() != A.rows() || Ah.cols() != A.cols()) {
      out.shaped = false;
      return out;
    }
    if (!Ah.allFinite()) {
      out.finite = false;
      return out;
    }
    out.final_rel_error = (Ah - A).norm() / A.norm();
    x_prev = x;
    eta_prev = eta;
  }
  return out;
}

void check_tall_estimate_converges(const ComponentInfo& info, const Shape&, const Options& opt, Reporter& r) {
  std::string refused;
  const auto shapes = accepted_shapes(info, opt, refused);
  if (shapes.empty())
    return r.skip("tall-converges", "not applicable: refuses m > n at construction (" + refused + ")");
  const bool is_static = has_trait(info, "static");
  std::mt19937_64 rng(opt.seed * 7919 + 13);
  double worst = 0.0;
  std::string broke;
  for (const auto& [m, n] : shapes) {
    for (int p = 0; p < 2 && broke.empty(); ++p) {
      const Matrix A = random_plant(m, n, 0.5, 2.0, rng);
      std::string error;
      auto est = make_tall(info, m, n, opt, error);
      est->reset(Vector::Zero(m), Vector::Zero(n));
      const Matrix A0 = est->jacobian();
      const TallRun run = drive_tall(*est, A, 40.0, rng);
      if (!run.shaped || A0.rows() != m || A0.cols() != n)
        broke = fmt::format("(m, n) = ({}, {}): Â is not m × n", m, n);
      else if (!run.finite)
        broke = fmt::format("(m, n) = ({}, {}): Â not finite", m, n);
      else if (is_static && est->jacobian() != A0)
        broke = fmt::format("(m, n) = ({}, {}): trait static, but Â changed", m, n);
      if (!is_static) worst = std::max(worst, run.final_rel_error);
    }
  }
  const bool ok = broke.empty() && worst <= kConvergedRelError;
  r.verdict(ok, "tall-converges",
            !broke.empty() ? broke
            : is_static    ? fmt::format("(m, n) = {}: static, Â m × n as configured", shapes_text(shapes))
                           : fmt::format("(m, n) = {}, 2 random m × n plants each, 40 s of multi-sine excitation of "
                                            "the n axes: worst final ‖Â − A‖/‖A‖ = {}",
                                         shapes_text(shapes), num(worst)),
            fmt::format("Â m × n, ≤ {} (static: unchanged)", num(kConvergedRelError)));
}

void check_tall_finite(const ComponentInfo& info, const Shape&, const Options& opt, Reporter& r) {
  std::string refused;
  const auto shapes = accepted_shapes(info, opt, refused);
  if (shapes.empty()) return r.skip("tall-finite", "not applicable: refuses m > n at construction (" + refused + ")");
  std::mt19937_64 rng(opt.seed * 7919 + 17);
  std::string broke;
  for (const auto& [m, n] : shapes) {
    std::string error;
    auto est = make_tall(info, m, n, opt, error);
    const TallRun run = drive_tall(*est, random_plant(m, n, 0.5, 2.0, rng), 4.0, rng, 200);
    if (!run.finite || !run.shaped) broke = fmt::format("(m, n) = ({}, {})", m, n);
  }
  r.verdict(broke.empty(), "tall-finite",
            broke.empty()
                ? fmt::format("(m, n) = {}: Â finite and m × n through a NaN δη and an Inf δx", shapes_text(shapes))
                : "Â not finite (or not m × n) after a NaN δη and an Inf δx at " + broke,
            "finite m × n Â");
}

// exploring() gets a u of n entries that sits at the head of a longer
// buffer: a write past n (an estimator that sizes u by m) shows in the tail.
void check_tall_exploring(const ComponentInfo& info, const Shape&, const Options& opt, Reporter& r) {
  std::string refused;
  const auto shapes = accepted_shapes(info, opt, refused);
  if (shapes.empty())
    return r.skip("tall-exploring", "not applicable: refuses m > n at construction (" + refused + ")");
  constexpr double kSentinel = -7.25e99;
  std::mt19937_64 rng(opt.seed * 7919 + 19);
  std::string broke;
  int explored = 0;
  for (const auto& [m, n] : shapes) {
    std::string error;
    auto est = make_tall(info, m, n, opt, error);
    const Matrix A = random_plant(m, n, 0.5, 2.0, rng);
    Vector x = Vector::Zero(n), eta = Vector::Zero(m), buffer = Vector::Constant(m + 4, kSentinel);
    est->reset(eta, x);
    for (int k = 1; k <= 2500 && broke.empty(); ++k) {
      buffer.setConstant(kSentinel);
      if (!est->exploring(buffer.head(n))) break;
      ++explored;
      if ((buffer.tail(m + 4 - n).array() != kSentinel).any())
        broke = fmt::format("(m, n) = ({}, {}): exploring() wrote past u's n entries", m, n);
      else if (!buffer.head(n).allFinite())
        broke = fmt::format("(m, n) = ({}, {}): exploring() wrote a non-finite u", m, n);
      const Vector u = buffer.head(n), dx = u * kDt;
      x += dx;
      eta += A * dx;
      est->update(EstimatorInput{k * kDt, kDt, eta, x, A * dx, dx});
    }
  }
  r.verdict(broke.empty(), "tall-exploring",
            broke.empty() ? fmt::format("(m, n) = {}: {} exploring cycles, u written in its n entries only",
                                        shapes_text(shapes), explored)
                          : broke,
            "u has n entries");
}

}  // namespace

std::vector<Check> estimator_tall_checks() {
  return {
      {"tall-converges", "at m > n, Â is m × n and converges to a random m × n plant under excitation of the n axes",
       check_tall_estimate_converges},
      {"tall-finite", "at m > n, Â stays finite and m × n through NaN and Inf input", check_tall_finite},
      {"tall-exploring", "at m > n, exploring() writes the n entries of u and nothing past them", check_tall_exploring},
  };
}

}  // namespace softservo::conformance::detail
