// Controller checks at m > n (more feature values than robot axes, an
// m × n Â): on random m × n plants with the exact Â the law removes a
// reachable error, a passive law's H never increases, its max_velocity has
// n entries and holds, and a rank-deficient, zero or tiny Â gives finite
// output. A law that refuses m > n at construction (with a ConfigError
// saying why) is not applicable here.
#include "controller_loop.hpp"
#include "kit.hpp"

namespace softservo::conformance::detail {

namespace {

// The law at each tall shape it accepts, with two random plants there.
struct TallSetup {
  struct Case {
    int m, n;
    std::unique_ptr<Controller> law;
    std::vector<Matrix> plants;
  };
  std::vector<Case> cases;
  std::string refused;  // why the law refused the shapes it refused
  std::mt19937_64 rng;
};

std::unique_ptr<Controller> make_tall(const ComponentInfo& info, const Params& p, int m, int n, const Options& opt,
                                      std::string& error) {
  return make_as<Controller>(info, make_context(info, p, m, 0, opt.seed, n), error);
}

TallSetup tall_setup(const ComponentInfo& info, const Options& opt) {
  TallSetup s;
  s.rng.seed(opt.seed * 7919 + 5);
  for (const auto& [m, n] : tall_shapes()) {
    std::string error;
    auto law = make_tall(info, configured_params(info, m, opt), m, n, opt, error);
    if (!law) {
      if (s.refused.empty()) s.refused = fmt::format("m = {}, n = {}: {}", m, n, error);
      continue;
    }
    TallSetup::Case c{m, n, std::move(law), {}};
    for (int p = 0; p < 2; ++p) c.plants.push_back(random_plant(m, n, 0.5, 2.0, s.rng));
    s.cases.push_back(std::move(c));
  }
  return s;
}

// Skips `check` (true) when the law refuses every tall shape or is model-based.
bool not_applicable(const ComponentInfo& info, const TallSetup& s, const std::string& check, Reporter& r,
                    bool model_matters = true) {
  if (model_matters && has_trait(info, "model-based")) {
    r.skip(check, kModelReason);
    return true;
  }
  if (s.cases.empty()) {
    r.skip(check, "not applicable: refuses m > n at construction (" + s.refused + ")");
    return true;
  }
  return false;
}

std::string shapes_text(const TallSetup& s) {
  std::string out;
  for (const auto& c : s.cases) out += fmt::format("{}({}, {})", out.empty() ? "" : " ", c.m, c.n);
  return out;
}

struct TallRuns {
  double worst_final = 0.0, worst_h = 0.0;
  bool converged = true, finite = true;
};

TallRuns exact_tall_runs(TallSetup& s) {
  TallRuns out;
  for (auto& c : s.cases)
    for (const auto& A : c.plants) {
      const LoopRun run = simulate(*c.law, A, A, reachable_error(A, kE0, s.rng), 60.0, 0.0);
      out.finite = out.finite && run.finite;
      if (!run.finite || run.settle_time < 0) out.converged = false;
      if (!run.finite) continue;
      out.worst_final = std::max(out.worst_final, run.final_error.norm() / kE0);
      out.worst_h = std::max(out.worst_h, run.max_h_increase / std::max(1.0, std::abs(run.h0)));
    }
  return out;
}

void check_tall_law_converges(const ComponentInfo& info, const Shape&, const Options& opt, Reporter& r) {
  TallSetup s = tall_setup(info, opt);
  if (not_applicable(info, s, "tall-converges", r)) return;
  const TallRuns e = exact_tall_runs(s);
  r.verdict(e.converged && e.finite, "tall-converges",
            fmt::format("(m, n) = {}, 2 random m × n plants each, exact Â, a reachable ‖Δη(0)‖ = {}: worst "
                        "‖Δη(60 s)‖/‖Δη(0)‖ = {}",
                        shapes_text(s), num(kE0), e.finite ? num(e.worst_final) : "non-finite"),
            "≤ 1e-3 within 60 s, staying there");
}

void check_tall_passive(const ComponentInfo& info, const Shape&, const Options& opt, Reporter& r) {
  TallSetup s = tall_setup(info, opt);
  if (not_applicable(info, s, "tall-passive", r)) return;
  if (!has_trait(info, "passive")) {
    r.skip("tall-passive", "not applicable: the law does not declare the trait passive");
    return;
  }
  const TallRuns e = exact_tall_runs(s);
  r.verdict(e.finite && e.worst_h <= 1e-9, "tall-passive",
            fmt::format("(m, n) = {}: largest one-cycle increase of H = {} (relative to max(1, H(0)))", shapes_text(s),
                        e.finite ? num(e.worst_h) : "non-finite"),
            "H never increases (≤ 1e-9 relative)");
}

void check_tall_velocity_limit(const ComponentInfo& info, const Shape&, const Options& opt, Reporter& r) {
  const ParamSpec* spec = find_param(info, "max_velocity");
  TallSetup s = tall_setup(info, opt);
  if (not_applicable(info, s, "tall-velocity-limit", r, false)) return;
  if (!spec || spec->type() != ParamType::Doubles) {
    r.skip("tall-velocity-limit", "not applicable: declares no max_velocity array");
    return;
  }
  double worst = 0.0;  // max |u_i| / limit_i
  bool over = false;   // some |u_i| > limit_i
  std::string broke;
  for (auto& c : s.cases) {
    const Matrix& A = c.plants.front();
    const Vector e0 = random_error(c.m, 10 * kE0, s.rng);
    const double peak = simulate(*c.law, A, A, e0, 10.0, 0.0).max_u;
    Doubles limits(static_cast<std::size_t>(c.n));  // one per robot axis, each its own
    for (int j = 0; j < c.n; ++j) limits[static_cast<std::size_t>(j)] = peak * (0.2 + 0.1 * j);
    Params limited = configured_params(info, c.m, opt);
    limited.set("max_velocity", limits);
    std::string error;
    auto law = make_tall(info, limited, c.m, c.n, opt, error);
    if (!law || !(peak > 0)) {
      broke = fmt::format("(m, n) = ({}, {}): {}", c.m, c.n,
                          !law ? "does not construct with n limits: " + error : "commands no motion");
      break;
    }
    // The check's own loop: the per-axis ratio, which LoopRun does not keep.
    law->reset(c.m);
    ControlOutput out(c.m, c.n);
    Vector eta = e0, x = Vector::Zero(c.n);
    for (int k = 0; k < 2500; ++k) {
      law->update(ControlInput{k * kDt, kDt, eta, eta, x, A}, out);
      if (!out.u.allFinite()) break;
      for (int j = 0; j < c.n; ++j) {
        const double limit = limits[static_cast<std::size_t>(j)];
        worst = std::max(worst, std::abs(out.u(j)) / limit);
        over = over || std::abs(out.u(j)) > limit;  // exactly as the host's guard compares
      }
      eta += A * out.u * kDt;
      x += out.u * kDt;
    }
  }
  r.verdict(broke.empty() && !over, "tall-velocity-limit",
            broke.empty() ? fmt::format("(m, n) = {}, max_velocity one per robot axis (0.2, 0.3, … of the "
                                        "unlimited peak): max |u_j|/limit_j = {}",
                                        shapes_text(s), num(worst))
                          : broke,
            "≤ 1 on every axis: |u_j| ≤ limit_j, compared exactly as the host's guard does");
}

// Rank-deficient (two axes that move η alike), zero and tiny m × n Â.
std::vector<std::pair<const char*, Matrix>> tall_singular_cases(int m, int n, std::mt19937_64& rng) {
  Matrix twins = random_plant(m, n, 0.5, 2.0, rng);
  if (n > 1) twins.col(n - 1) = twins.col(0);
  Matrix tiny = Matrix::Zero(m, n);
  tiny.topRows(n) = 1e-9 * Matrix::Identity(n, n);
  return {{"rank-deficient", n > 1 ? twins : Matrix::Zero(m, n)}, {"zero", Matrix::Zero(m, n)}, {"1e-9·I", tiny}};
}

void check_tall_near_singular(const ComponentInfo& info, const Shape&, const Options& opt, Reporter& r) {
  TallSetup s = tall_setup(info, opt);
  if (not_applicable(info, s, "tall-near-singular", r, false)) return;
  std::string broke;
  for (auto& c : s.cases) {
    ControlOutput out(c.m, c.n);
    const Vector x = Vector::Zero(c.n);
    for (const auto& [name, Ahat] : tall_singular_cases(c.m, c.n, s.rng)) {
      c.law->reset(c.m);
      const Vector e = random_error(c.m, kE0, s.rng);
      for (int k = 0; k < 100 && broke.empty(); ++k) {
        c.law->update(ControlInput{k * kDt, kDt, e, e, x, Ahat}, out);
        if (!out.u.allFinite() || !out.p.allFinite() || !std::isfinite(out.energy))
          broke = fmt::format("{} Â at (m, n) = ({}, {})", name, c.m, c.n);
      }
    }
  }
  r.verdict(broke.empty(), "tall-near-singular",
            broke.empty() ? fmt::format("(m, n) = {}: u, p, H finite over 100 cycles for rank-deficient, zero "
                                        "and 1e-9·I Â",
                                        shapes_text(s))
                          : "non-finite output for " + broke,
            "finite output");
}

}  // namespace

std::vector<Check> controller_tall_checks() {
  return {
      {"tall-converges", "at m > n, with an exact m × n Â a reachable error falls below 1e-3 of its start",
       check_tall_law_converges},
      {"tall-passive", "(trait passive) at m > n the energy H never increases with an exact Â", check_tall_passive},
      {"tall-velocity-limit", "at m > n the law's max_velocity has n entries and none is exceeded",
       check_tall_velocity_limit},
      {"tall-near-singular", "at m > n, u, p and H stay finite for rank-deficient, zero and tiny Â",
       check_tall_near_singular},
  };
}

}  // namespace softservo::conformance::detail
