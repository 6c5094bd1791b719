// Controller checks on a linear plant η̇ = A u (+ d): convergence with an
// exact Â, H non-increasing for passive laws, boundedness under a bounded
// disturbance, the law's own velocity limit, and finite output on a
// near-singular Â.
#include "kit.hpp"

#include <cmath>
#include <limits>

namespace softservo::conformance::detail {

namespace {

constexpr double kDt = 0.004;

struct LoopRun {
  Vector initial_error, final_error;
  double max_error = 0.0, max_error_late = 0.0;  // ‖Δη‖ overall / in the second half
  double max_u = 0.0;                            // max_i |u_i|
  double max_h_increase = 0.0, h0 = 0.0;         // largest H(k+1) − H(k)
  double settle_time = -1.0;                     // first time ‖Δη‖ ≤ 1e-3 ‖Δη0‖ (and stays)
  bool finite = true;
};

// Runs the law on η̇ = A u + d(t) from Δη(0) = e0, with Â = Ahat.
LoopRun simulate(Controller& law, const Matrix& A, const Matrix& Ahat, const Vector& e0, double seconds,
                 double disturbance) {
  const int m = static_cast<int>(A.rows());
  law.reset(m);
  Vector x = Vector::Zero(m), eta = e0;  // target η* = 0
  ControlOutput out(m);
  LoopRun run;
  run.initial_error = e0;
  const int cycles = static_cast<int>(seconds / kDt);
  double h_prev = std::numeric_limits<double>::quiet_NaN();
  for (int k = 0; k < cycles; ++k) {
    const double t = k * kDt;
    law.update(ControlInput{t, kDt, eta, eta, x, Ahat}, out);
    if (!out.u.allFinite() || !out.p.allFinite() || !std::isfinite(out.energy)) {
      run.finite = false;
      return run;
    }
    if (k == 0) run.h0 = out.energy;
    if (k > 0) run.max_h_increase = std::max(run.max_h_increase, out.energy - h_prev);
    h_prev = out.energy;
    run.max_u = std::max(run.max_u, out.u.cwiseAbs().maxCoeff());
    Vector d = Vector::Zero(m);
    for (int i = 0; i < m; ++i) d(i) = disturbance * std::sin(2 * M_PI * (0.3 + 0.17 * i) * t + i);
    eta += (A * out.u + d) * kDt;
    x += out.u * kDt;
    const double e = eta.norm();
    run.max_error = std::max(run.max_error, e);
    if (k >= cycles / 2) run.max_error_late = std::max(run.max_error_late, e);
    if (e <= 1e-3 * e0.norm()) {
      if (run.settle_time < 0) run.settle_time = t;
    } else {
      run.settle_time = -1.0;
    }
  }
  run.final_error = eta;
  return run;
}

Vector random_error(int m, double norm, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Vector e(m);
  for (int i = 0; i < m; ++i) e(i) = g(rng);
  return e * (norm / e.norm());
}

// A law built from its defaults, with what every check of it shares.
struct LawUnderTest {
  const ComponentInfo& info;
  int m;
  Controller& law;
  const std::vector<Matrix>& plants;  // 3 random plants, singular values in [0.5, 2]
  double e0_norm;                     // ‖Δη(0)‖ of the closed-loop runs
  std::mt19937_64& rng;
};

// Convergence and passivity (same runs), then boundedness under a bounded
// disturbance, all with the exact Â.
void check_closed_loop(const LawUnderTest& t, Reporter& r) {
  const int m = t.m;
  const double e0_norm = t.e0_norm;
  double worst_final = 0.0, worst_settle = 0.0, worst_h = 0.0, h0 = 0.0;
  bool converged = true, finite = true;
  for (const auto& A : t.plants) {
    const LoopRun run = simulate(t.law, A, A, random_error(m, e0_norm, t.rng), 60.0, 0.0);
    finite = finite && run.finite;
    if (!run.finite) {
      converged = false;
      continue;
    }
    worst_final = std::max(worst_final, run.final_error.norm() / e0_norm);
    if (run.settle_time < 0) converged = false;
    else worst_settle = std::max(worst_settle, run.settle_time);
    worst_h = std::max(worst_h, run.max_h_increase / std::max(1.0, std::abs(run.h0)));
    h0 = std::max(h0, run.h0);
  }
  r.verdict(converged && finite, "converges",
            fmt::format("3 random {}×{} plants, exact Â, ‖Δη(0)‖ = {}: worst ‖Δη(60 s)‖/‖Δη(0)‖ = {}{}", m, m,
                        num(e0_norm), finite ? num(worst_final) : "non-finite",
                        converged ? fmt::format(", below 1e-3 after {} s", num(worst_settle)) : ""),
            "≤ 1e-3 within 60 s, staying there");
  if (has_trait(t.info, "passive"))
    r.verdict(finite && worst_h <= 1e-9, "passive",
              fmt::format("largest one-cycle increase of H = {} (relative to max(1, H(0)) = {})", num(worst_h),
                          num(std::max(1.0, h0))),
              "H never increases (≤ 1e-9 relative)");
  else
    r.skip("passive", "not applicable: the law does not declare the trait passive");

  // Bounded disturbance: the error must not grow past where it started.
  double worst_late = 0.0, worst_any = 0.0;
  bool dfinite = true;
  const double d0 = 1.0;
  for (const auto& A : t.plants) {
    const LoopRun run = simulate(t.law, A, A, random_error(m, e0_norm, t.rng), 60.0, d0);
    dfinite = dfinite && run.finite;
    worst_late = std::max(worst_late, run.max_error_late / e0_norm);
    worst_any = std::max(worst_any, run.max_error / e0_norm);
  }
  r.verdict(dfinite && worst_late <= 1.0 && worst_any <= 10.0, "bounded-disturbance",
            fmt::format("disturbance |d_i| ≤ {} η unit/s: max ‖Δη‖/‖Δη(0)‖ = {} overall, {} in the second half",
                        num(d0), dfinite ? num(worst_any) : "non-finite", dfinite ? num(worst_late) : "-"),
            "finite, ≤ 10 overall and ≤ 1 in the second half");
}

// Velocity limit: set max_velocity to a quarter of what the unlimited law
// commands, then no |u_i| may exceed it. `make` builds the law from other
// parameters (and sets `error` when it cannot).
template <class MakeLaw>
void check_velocity_limit(const LawUnderTest& t, const Params& defaults, MakeLaw&& make, const std::string& error,
                          Reporter& r) {
  const int m = t.m;
  const ParamSpec* spec = find_param(t.info, "max_velocity");
  if (!spec) {
    r.skip("velocity-limit",
           "not applicable: declares no max_velocity parameter (the host's [safety] max_velocity still applies)");
    return;
  }
  const Matrix& A = t.plants.front();
  const Vector e0 = random_error(m, 10 * t.e0_norm, t.rng);
  const LoopRun free_run = simulate(t.law, A, A, e0, 10.0, 0.0);
  const double limit = 0.25 * free_run.max_u;
  Params limited = defaults;
  if (spec->type() == ParamType::Double) limited.set("max_velocity", limit);
  else
    limited.set("max_velocity", Doubles(spec->size() > 0 ? static_cast<std::size_t>(spec->size())
                                                          : (spec->scalar_ok() ? 1u : static_cast<std::size_t>(m)),
                                        limit));
  auto limited_law = make(limited);
  if (!limited_law || !(limit > 0)) {
    r.fail("velocity-limit",
           !limited_law ? "does not construct with max_velocity = " + num(limit) + ": " + error
                        : "the unlimited law commanded no motion (max |u| = " + num(free_run.max_u) + ")",
           "constructs with a limit and moves");
    return;
  }
  const LoopRun run = simulate(*limited_law, A, A, e0, 10.0, 0.0);
  r.verdict(run.finite && run.max_u <= limit * (1 + 1e-9), "velocity-limit",
            fmt::format("max_velocity = {} (¼ of the unlimited peak {}): max |u_i| = {}", num(limit),
                        num(free_run.max_u), run.finite ? num(run.max_u) : "non-finite"),
            "≤ max_velocity");
}

// Near-singular and singular Â: u, p and H stay finite.
void check_near_singular(const LawUnderTest& t, Reporter& r) {
  const int m = t.m;
  const Matrix U = random_orthogonal(m, t.rng), V = random_orthogonal(m, t.rng);
  struct Case {
    const char* name;
    Matrix Ahat;
  };
  Vector sigma = Vector::Ones(m);
  sigma(m - 1) = 1e-12;
  Vector sigma0 = Vector::Ones(m);
  sigma0(m - 1) = 0.0;
  const Case cases[] = {{"σ_min = 1e-12", U * sigma.asDiagonal() * V.transpose()},
                        {"rank-deficient", U * sigma0.asDiagonal() * V.transpose()},
                        {"zero", Matrix::Zero(m, m)},
                        {"1e-9·I", Matrix::Identity(m, m) * 1e-9}};
  // Open loop (a fixed Δη): closing it through a plant the wrong Â does
  // not describe would make the *plant* blow up, not the law.
  std::string broke;
  double max_u = 0.0;
  ControlOutput out(m);
  const Vector x = Vector::Zero(m);
  for (const auto& c : cases) {
    t.law.reset(m);
    const Vector e = random_error(m, t.e0_norm, t.rng);
    for (int k = 0; k < 100; ++k) {
      t.law.update(ControlInput{k * kDt, kDt, e, e, x, c.Ahat}, out);
      if ((!out.u.allFinite() || !out.p.allFinite() || !std::isfinite(out.energy)) && broke.empty()) broke = c.name;
      if (out.u.allFinite()) max_u = std::max(max_u, out.u.cwiseAbs().maxCoeff());
    }
  }
  r.verdict(broke.empty(), "near-singular",
            broke.empty() ? fmt::format("u, p, H finite over 100 cycles at a fixed Δη for σ_min = 1e-12, "
                                        "rank-deficient, zero and 1e-9·I Â (max |u_i| = {})",
                                        num(max_u))
                          : std::string("non-finite output for Â ") + broke,
            "finite output");
}

}  // namespace

void check_controller(const ComponentInfo& info, const Shape& shape, const Options& opt, Reporter& r) {
  const int m = shape.task_dim;
  std::string error;
  auto make = [&](const Params& p) {
    auto ctx = make_context(info, p, m, 0, opt.seed);
    return make_as<Controller>(info, ctx, error);
  };
  const Params defaults = default_params(info, m);
  auto law = make(defaults);
  if (!law) {
    r.fail("construct", error, "constructs");
    return;
  }
  std::mt19937_64 rng(opt.seed * 104729 + 11);
  std::vector<Matrix> plants;
  for (int p = 0; p < 3; ++p) plants.push_back(random_plant(m, 0.5, 2.0, rng));
  const LawUnderTest t{info, m, *law, plants, 10.0, rng};

  if (has_trait(info, "model-based")) {
    const std::string reason =
        "not applicable: model-based law (trait model-based) ignores Â, so an arbitrary plant is outside its model";
    r.skip("converges", reason);
    r.skip("passive", reason);
    r.skip("bounded-disturbance", reason);
  } else {
    check_closed_loop(t, r);
  }
  check_velocity_limit(t, defaults, make, error, r);
  check_near_singular(t, r);
}

}  // namespace softservo::conformance::detail
