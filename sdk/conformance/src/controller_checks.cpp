// Controller checks on a linear plant η̇ = A u (+ d): convergence with an
// exact Â, H non-increasing for passive laws, boundedness under a bounded
// disturbance, the law's own velocity limit, and finite output on a
// near-singular Â.
#include "controller_exact_checks.hpp"
#include "controller_loop.hpp"
#include "kit.hpp"

#include "softservo/conformance/allocation_counter.hpp"

#include <cmath>
#include <limits>

namespace softservo::conformance::detail {

namespace {

struct LawSetup {
  int m = 0;
  Params defaults;
  std::unique_ptr<Controller> law;
  std::vector<Matrix> plants;
  bool model_based = false;
  std::mt19937_64 rng;
};

std::unique_ptr<Controller> make_law(const ComponentInfo& info, const Params& p, int m, const Options& opt,
                                     std::string& error) {
  return make_as<Controller>(info, make_context(info, p, m, 0, opt.seed), error);
}

// The law from the configured parameters and the three random plants every
// check uses (the same draws as before the checks were split).
LawSetup law_setup(const ComponentInfo& info, const Shape& shape, const Options& opt) {
  LawSetup s;
  s.m = shape.task_dim;
  s.defaults = configured_params(info, s.m, opt);
  std::string error;
  s.law = make_law(info, s.defaults, s.m, opt, error);
  if (!s.law) throw Error("does not construct any more: " + error);
  s.rng.seed(opt.seed * 104729 + 11);
  for (int p = 0; p < 3; ++p) s.plants.push_back(random_plant(s.m, 0.5, 2.0, s.rng));
  s.model_based = has_trait(info, "model-based");
  return s;
}

struct ExactRuns {
  double worst_final = 0.0, worst_settle = 0.0, worst_h = 0.0, h0 = 0.0;
  bool converged = true, finite = true;
};

ExactRuns exact_runs(LawSetup& su) {
  ExactRuns out;
  for (const auto& A : su.plants) {
    const LoopRun run = simulate(*su.law, A, A, random_error(su.m, kE0, su.rng), 60.0, 0.0);
    out.finite = out.finite && run.finite;
    if (!run.finite) {
      out.converged = false;
      continue;
    }
    out.worst_final = std::max(out.worst_final, run.final_error.norm() / kE0);
    if (run.settle_time < 0)
      out.converged = false;
    else
      out.worst_settle = std::max(out.worst_settle, run.settle_time);
    out.worst_h = std::max(out.worst_h, run.max_h_increase / std::max(1.0, std::abs(run.h0)));
    out.h0 = std::max(out.h0, run.h0);
  }
  return out;
}

void check_controller_converges(const ComponentInfo& info, const Shape& shape, const Options& opt, Reporter& r) {
  LawSetup su = law_setup(info, shape, opt);
  if (su.model_based) {
    r.skip("converges", kModelReason);
    return;
  }
  const ExactRuns e = exact_runs(su);
  r.verdict(e.converged && e.finite, "converges",
            fmt::format("3 random {}×{} plants, exact Â, ‖Δη(0)‖ = {}: worst ‖Δη(60 s)‖/‖Δη(0)‖ = {}{}", su.m, su.m,
                        num(kE0), e.finite ? num(e.worst_final) : "non-finite",
                        e.converged ? fmt::format(", below 1e-3 after {} s", num(e.worst_settle)) : ""),
            "≤ 1e-3 within 60 s, staying there");
}

void check_passive(const ComponentInfo& info, const Shape& shape, const Options& opt, Reporter& r) {
  LawSetup su = law_setup(info, shape, opt);
  if (su.model_based) {
    r.skip("passive", kModelReason);
    return;
  }
  if (!has_trait(info, "passive")) {
    r.skip("passive", "not applicable: the law does not declare the trait passive");
    return;
  }
  const ExactRuns e = exact_runs(su);
  r.verdict(e.finite && e.worst_h <= 1e-9, "passive",
            fmt::format("largest one-cycle increase of H = {} (relative to max(1, H(0)) = {})", num(e.worst_h),
                        num(std::max(1.0, e.h0))),
            "H never increases (≤ 1e-9 relative)");
}

void check_bounded_disturbance(const ComponentInfo& info, const Shape& shape, const Options& opt, Reporter& r) {
  LawSetup su = law_setup(info, shape, opt);
  if (su.model_based) {
    r.skip("bounded-disturbance", kModelReason);
    return;
  }
  exact_runs(su);  // the same random draws as before: the disturbance runs follow them
  // Bounded disturbance: the error must not grow past where it started.
  double worst_late = 0.0, worst_any = 0.0;
  bool dfinite = true;
  const double d0 = 1.0;
  for (const auto& A : su.plants) {
    const LoopRun run = simulate(*su.law, A, A, random_error(su.m, kE0, su.rng), 60.0, d0);
    dfinite = dfinite && run.finite;
    worst_late = std::max(worst_late, run.max_error_late / kE0);
    worst_any = std::max(worst_any, run.max_error / kE0);
  }
  r.verdict(dfinite && worst_late <= 1.0 && worst_any <= 10.0, "bounded-disturbance",
            fmt::format("disturbance |d_i| ≤ {} η unit/s: max ‖Δη‖/‖Δη(0)‖ = {} overall, {} in the second half",
                        num(d0), dfinite ? num(worst_any) : "non-finite", dfinite ? num(worst_late) : "-"),
            "finite, ≤ 10 overall and ≤ 1 in the second half");
}

void check_controller_velocity_limit(const ComponentInfo& info, const Shape& shape, const Options& opt, Reporter& r) {
  LawSetup su = law_setup(info, shape, opt);
  const int m = su.m;
  std::string error;
  // Velocity limit: set max_velocity to a quarter of what the unlimited law
  // commands, then no |u_i| may exceed it.
  if (const ParamSpec* spec = find_param(info, "max_velocity")) {
    const Matrix& A = su.plants.front();
    const Vector e0 = random_error(m, 10 * kE0, su.rng);
    const LoopRun free_run = simulate(*su.law, A, A, e0, 10.0, 0.0);
    const double limit = 0.25 * free_run.max_u;
    Params limited = su.defaults;
    if (spec->type() == ParamType::Double)
      limited.set("max_velocity", limit);
    else
      limited.set("max_velocity", Doubles(spec->size() > 0 ? static_cast<std::size_t>(spec->size())
                                                           : (spec->scalar_ok() ? 1u : static_cast<std::size_t>(m)),
                                          limit));
    auto limited_law = make_law(info, limited, m, opt, error);
    if (!limited_law || !(limit > 0)) {
      r.fail("velocity-limit",
             !limited_law ? "does not construct with max_velocity = " + num(limit) + ": " + error
                          : "the unlimited law commanded no motion (max |u| = " + num(free_run.max_u) + ")",
             "constructs with a limit and moves");
    } else {
      const LoopRun run = simulate(*limited_law, A, A, e0, 10.0, 0.0);
      const LimitTrials trials = velocity_limit_trials(info, *spec, su.defaults, m, opt);
      r.verdict(run.finite && run.max_u <= limit && trials.error.empty() && trials.over == 0, "velocity-limit",
                fmt::format("max_velocity = {} (¼ of the unlimited peak {}): max |u_i| = {}; {}", num(limit),
                            num(free_run.max_u), run.finite ? num(run.max_u) : "non-finite", describe(trials)),
                "|u_i| ≤ max_velocity, compared exactly as the host's guard does (softservo::scale_into_limits "
                "clamps the product's last ulp)");
    }
  } else {
    r.skip("velocity-limit",
           "not applicable: declares no max_velocity parameter (the host's [safety] max_velocity still applies)");
  }
}

// The Â cases of near-singular, on fixed random singular vectors.
std::vector<std::pair<const char*, Matrix>> singular_cases(int m, std::mt19937_64& rng) {
  const Matrix U = random_orthogonal(m, rng), V = random_orthogonal(m, rng);
  Vector sigma = Vector::Ones(m);
  sigma(m - 1) = 1e-12;
  Vector sigma0 = Vector::Ones(m);
  sigma0(m - 1) = 0.0;
  return {{"σ_min = 1e-12", U * sigma.asDiagonal() * V.transpose()},
          {"rank-deficient", U * sigma0.asDiagonal() * V.transpose()},
          {"zero", Matrix::Zero(m, m)},
          {"1e-9·I", Matrix::Identity(m, m) * 1e-9}};
}

void check_near_singular(const ComponentInfo& info, const Shape& shape, const Options& opt, Reporter& r) {
  LawSetup su = law_setup(info, shape, opt);
  const int m = su.m;
  // Near-singular and singular Â: u, p and H stay finite. Open loop (a fixed
  // Δη): closing it through a plant the wrong Â does not describe would make
  // the *plant* blow up, not the law.
  std::string broke;
  double max_u = 0.0;
  ControlOutput out(m);
  const Vector x = Vector::Zero(m);
  for (const auto& [name, Ahat] : singular_cases(m, su.rng)) {
    su.law->reset(m);
    const Vector e = random_error(m, kE0, su.rng);
    for (int k = 0; k < 100; ++k) {
      su.law->update(ControlInput{k * kDt, kDt, e, e, x, Ahat}, out);
      if ((!out.u.allFinite() || !out.p.allFinite() || !std::isfinite(out.energy)) && broke.empty()) broke = name;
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

void check_controller_no_alloc(const ComponentInfo& info, const Shape& shape, const Options& opt, Reporter& r) {
  if (!allocation_counter_ready(r, "no-alloc")) return;
  LawSetup su = law_setup(info, shape, opt);
  const int m = su.m;
  // The closed loop of `converges`, then the singular Â cases, all buffers
  // prepared before counting.
  const Matrix& A = su.plants.front();
  const auto singular = singular_cases(m, su.rng);
  ControlOutput out(m);
  Vector eta = random_error(m, kE0, su.rng), x = Vector::Zero(m), step(m);
  Vector log_buffer(static_cast<Eigen::Index>(su.law->log_columns().size()));
  su.law->reset(m);
  su.law->update(ControlInput{0.0, kDt, eta, eta, x, A}, out);  // warm-up
  su.law->log_values(log_buffer);
  const int cycles = 500;
  const AllocationCount n = count_allocations(
      [&] {
        for (int k = 1; k <= cycles; ++k) {
          su.law->update(ControlInput{k * kDt, kDt, eta, eta, x, A}, out);
          su.law->log_values(log_buffer);
          step.noalias() = A * out.u;
          eta += step * kDt;
          x += out.u * kDt;
        }
        for (const auto& c : singular)
          for (int k = 0; k < 20; ++k) su.law->update(ControlInput{k * kDt, kDt, eta, eta, x, c.second}, out);
      },
      CountedThreads::Calling);
  report_allocations(
      r, "no-alloc",
      fmt::format("{} closed-loop cycles of update and log_values, and 80 updates with singular Â", cycles),
      n.allocations, n.frees, n.bytes);
}

}  // namespace

std::vector<Check> controller_checks() {
  return {
      {"converges", "with an exact Â the error falls below 1e-3 of its start within 60 s on three random plants",
       check_controller_converges},
      {"passive", "(trait passive) the energy H never increases with an exact Â", check_passive},
      {"bounded-disturbance", "a bounded disturbance keeps the error bounded", check_bounded_disturbance},
      {"velocity-limit",
       "the law's own max_velocity is never exceeded, by one ulp either, over 300 random limits and peaks",
       check_controller_velocity_limit},
      {"near-singular", "u, p and H stay finite for singular, rank-deficient, zero and tiny Â", check_near_singular},
      {"deterministic", "bit-identical u, p and H for the same inputs after reset() and in a second instance",
       check_controller_deterministic},
      {"no-alloc", "update and log_values make no heap call (malloc level), singular Â included",
       check_controller_no_alloc},
  };
}

}  // namespace softservo::conformance::detail
