// Estimator checks on random linear plants η = A x: convergence to A under
// persistent excitation, no change on δx = 0, boundedness under observation
// noise (with excitation, and noise only), a finite Â whatever the input,
// recovery from one NaN / Inf / spike, an exploration phase that ends, and
// no allocation in the [loop] calls.
#include "kit.hpp"

#include "softservo/conformance/allocation_counter.hpp"

#include <cmath>
#include <limits>

namespace softservo::conformance::detail {

namespace {

struct PlantRun {
  double final_rel_error = 0.0;
  double time_to_tolerance = -1.0;  // s, or −1 if never
  double max_norm = 0.0;            // max ‖Â‖_F over the run
  bool finite = true;
};

// One bad input, at one cycle of a drive: what replaces δη or δx there.
struct Poison {
  const char* name = nullptr;  // null: none
  int cycle = 0;
  bool on_dx = false;
  double value = 0.0;  // NaN, Inf, or a spike (added to entry 0)
};

// Drives the estimator with a smooth multi-sine excitation on a linear
// plant; observation noise of std `noise` is added to η; `poison` replaces
// one cycle's δη or δx (η and x themselves stay true).
PlantRun drive(Estimator& est, const Matrix& A, double seconds, double noise, std::mt19937_64& rng,
               const Poison& poison = {}) {
  const int m = static_cast<int>(A.rows());
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> phase(0.0, 6.283);
  Vector phi(m);
  for (int i = 0; i < m; ++i) phi(i) = phase(rng);
  auto x_at = [&](double t) {
    Vector x(m);
    for (int i = 0; i < m; ++i) x(i) = 0.01 * std::sin(2 * M_PI * (0.4 + 0.27 * i) * t + phi(i));
    return x;
  };
  auto observe = [&](const Vector& x) {
    Vector eta = A * x;
    if (noise > 0)
      for (int i = 0; i < m; ++i) eta(i) += noise * g(rng);
    return eta;
  };
  Vector x_prev = x_at(0), eta_prev = observe(x_prev);
  est.reset(eta_prev, x_prev);
  PlantRun out;
  const int cycles = static_cast<int>(seconds / kDt);
  for (int k = 1; k <= cycles; ++k) {
    const double t = k * kDt;
    const Vector x = x_at(t), eta = observe(x);
    Vector deta = eta - eta_prev, dx = x - x_prev;
    if (poison.name && k == poison.cycle) {
      Vector& v = poison.on_dx ? dx : deta;
      v(0) = std::isfinite(poison.value) ? v(0) + poison.value : poison.value;
    }
    est.update(EstimatorInput{t, kDt, eta, x, deta, dx});
    const Matrix& Ah = est.jacobian();
    if (!Ah.allFinite()) {
      out.finite = false;
      out.max_norm = std::numeric_limits<double>::infinity();
      out.final_rel_error = std::numeric_limits<double>::infinity();
      return out;
    }
    out.max_norm = std::max(out.max_norm, Ah.norm());
    const double rel = (Ah - A).norm() / A.norm();
    if (rel <= kConvergedRelError && out.time_to_tolerance < 0) out.time_to_tolerance = t;
    if (rel > kConvergedRelError) out.time_to_tolerance = -1.0;  // must stay converged
    out.final_rel_error = rel;
    x_prev = x;
    eta_prev = eta;
  }
  return out;
}

struct PlantSetup {
  int m;
  bool is_static;
  std::vector<Matrix> plants;  // three random plants, singular values in [0.5, 2]
};

PlantSetup plant_setup(const ComponentInfo& info, const Shape& shape, std::mt19937_64& rng) {
  PlantSetup s{shape.task_dim, has_trait(info, "static"), {}};
  for (int p = 0; p < 3; ++p) s.plants.push_back(random_plant(s.m, 0.5, 2.0, rng));
  return s;
}

// A fresh estimator from the configured parameters; throws (a FAIL of the
// running check) when it does not construct.
std::unique_ptr<Estimator> fresh(const ComponentInfo& info, int m, const Options& opt, const Params* params = nullptr) {
  std::string error;
  auto est = make_as<Estimator>(
      info, make_context(info, params ? *params : configured_params(info, m, opt), m, 0, opt.seed), error);
  if (!est) throw Error("does not construct any more: " + error);
  return est;
}

// The largest ‖Â‖_F of noise-free runs on the plants (the scale noise is
// compared with).
double clean_scale(const ComponentInfo& info, const PlantSetup& s, const Options& opt, std::mt19937_64& rng) {
  double scale = 0.0;
  for (const auto& A : s.plants) {
    auto est = fresh(info, s.m, opt);
    scale = std::max(scale, drive(*est, A, 40.0, 0.0, rng).max_norm);
  }
  return scale;
}

void check_estimator_converges(const ComponentInfo& info, const Shape& shape, const Options& opt, Reporter& r) {
  std::mt19937_64 rng(opt.seed * 7919 + 3);
  const PlantSetup su = plant_setup(info, shape, rng);
  const int m = su.m;
  double worst_final = 0.0, worst_time = 0.0;
  bool all_converged = true, unchanged = true;
  for (const auto& A : su.plants) {
    auto est = fresh(info, m, opt);
    Matrix A0;
    if (su.is_static) {
      est->reset(Vector::Zero(m), Vector::Zero(m));
      A0 = est->jacobian();
    }
    const PlantRun run = drive(*est, A, 40.0, 0.0, rng);
    if (su.is_static) unchanged = unchanged && est->jacobian() == A0;
    worst_final = std::max(worst_final, run.final_rel_error);
    if (run.time_to_tolerance < 0)
      all_converged = false;
    else
      worst_time = std::max(worst_time, run.time_to_tolerance);
  }
  if (su.is_static)
    r.verdict(unchanged, "converges",
              unchanged ? "static estimator (trait static): Â stayed as configured under excitation"
                        : "trait static, but Â changed under excitation",
              "a static estimator keeps its configured Â");
  else
    r.verdict(all_converged, "converges",
              fmt::format(
                  "3 random {}×{} plants, 40 s of multi-sine excitation: worst final ‖Â − A‖/‖A‖ = {}{}", m, m,
                  num(worst_final),
                  all_converged ? fmt::format(", within {} after {} s", num(kConvergedRelError), num(worst_time)) : ""),
              fmt::format("≤ {} and staying there", num(kConvergedRelError)));
}

void check_still_on_zero_dx(const ComponentInfo& info, const Shape& shape, const Options& opt, Reporter& r) {
  // δx = 0: no information, so no change — with δη = 0 and with δη ≠ 0
  // (the object moving while the robot stands still).
  std::mt19937_64 rng(opt.seed * 7919 + 5);
  const int m = shape.task_dim;
  auto est = fresh(info, m, opt);
  const Vector zero = Vector::Zero(m);
  est->reset(zero, zero);
  const Matrix A0 = est->jacobian();
  std::normal_distribution<double> g(0.0, 1e-3);
  double worst_change = 0.0;
  for (int k = 1; k <= 500; ++k) {
    Vector deta = zero;
    if (k > 250)
      for (int i = 0; i < m; ++i) deta(i) = g(rng);
    est->update(EstimatorInput{k * kDt, kDt, deta, zero, deta, zero});
    worst_change = std::max(worst_change, (est->jacobian() - A0).cwiseAbs().maxCoeff());
  }
  r.verdict(worst_change == 0.0, "still-on-zero-dx",
            fmt::format("max |ΔÂ| = {} over 250 cycles of δx = δη = 0 and 250 of δx = 0, δη noise", num(worst_change)),
            "Â unchanged (0)");
}

// Noise only: the robot stands still up to encoder noise (σ 1e-6 x unit), η
// carries sensor noise (σ 2e-4): nothing to learn, so Â must stay near Â(0).
double noise_only_max_norm(Estimator& est, const Matrix& A, double seconds, std::mt19937_64& rng, bool& finite) {
  const int m = static_cast<int>(A.rows());
  std::normal_distribution<double> gx(0.0, 1e-6), ge(0.0, 2e-4);
  const Vector x0 = Vector::Constant(m, 0.01);
  auto noisy = [&](const Vector& v, std::normal_distribution<double>& g) {
    Vector out = v;
    for (int i = 0; i < m; ++i) out(i) += g(rng);
    return out;
  };
  Vector x_prev = noisy(x0, gx), eta_prev = noisy(A * x0, ge);
  est.reset(eta_prev, x_prev);
  double max_norm = est.jacobian().norm();
  for (int k = 1; k <= static_cast<int>(seconds / kDt); ++k) {
    const Vector x = noisy(x0, gx), eta = noisy(A * x0, ge);
    const Vector deta = eta - eta_prev, dx = x - x_prev;
    est.update(EstimatorInput{k * kDt, kDt, eta, x, deta, dx});
    if (!est.jacobian().allFinite()) {
      finite = false;
      return std::numeric_limits<double>::infinity();
    }
    max_norm = std::max(max_norm, est.jacobian().norm());
    x_prev = x;
    eta_prev = eta;
  }
  return max_norm;
}

void check_bounded_noise(const ComponentInfo& info, const Shape& shape, const Options& opt, Reporter& r) {
  // Observation noise: Â must stay bounded — no more than 10× the largest
  // of ‖A‖, ‖Â(0)‖ and the noise-free run's own excursion — with the
  // excitation running, and with the robot standing still (noise only).
  std::mt19937_64 rng(opt.seed * 7919 + 3);
  const PlantSetup su = plant_setup(info, shape, rng);
  const double clean = clean_scale(info, su, opt, rng);
  double worst_excited = 0.0, worst_still = 0.0, max_excited = 0.0, max_still = 0.0;
  bool finite = true;
  for (const auto& A : su.plants) {
    auto est = fresh(info, su.m, opt);
    est->reset(Vector::Zero(su.m), Vector::Zero(su.m));
    const double a0 = est->jacobian().norm();
    const double scale = std::max({A.norm(), a0, clean});
    const PlantRun run = drive(*est, A, 40.0, 2e-4, rng);
    finite = finite && run.finite;
    max_excited = std::max(max_excited, run.max_norm);
    worst_excited = std::max(worst_excited, run.max_norm / scale);
    auto still = fresh(info, su.m, opt);
    const double n = noise_only_max_norm(*still, A, 40.0, rng, finite);
    max_still = std::max(max_still, n);
    worst_still = std::max(worst_still, n / scale);
  }
  r.verdict(finite && worst_excited <= 10.0 && worst_still <= 10.0, "bounded-noise",
            fmt::format("η noise σ = 2e-4: with excitation max ‖Â‖_F = {} ({}× the noise-free scale); noise only "
                        "(robot still, x noise σ = 1e-6, 40 s) max ‖Â‖_F = {} ({}×){}",
                        num(max_excited), num(worst_excited), num(max_still), num(worst_still),
                        finite ? "" : "; Â became non-finite"),
            "finite and ≤ 10× in both");
}

void check_estimator_finite(const ComponentInfo& info, const Shape& shape, const Options& opt, Reporter& r) {
  // Hostile input: Â finite after every update.
  const int m = shape.task_dim;
  auto est = fresh(info, m, opt);
  const Vector zero = Vector::Zero(m);
  est->reset(zero, zero);
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  struct Case {
    const char* name;
    double dx, deta;
  };
  const Case cases[] = {{"huge δx", 1e150, 1.0},  {"tiny δx, large δη", 1e-300, 1e3},
                        {"huge δη", 1e-3, 1e300}, {"denormal δx", 4.9e-324, 1.0},
                        {"NaN δη", 1e-3, nan},    {"Inf δx", inf, 1.0},
                        {"NaN δx", nan, 1.0},     {"normal", 1e-3, 1e-3}};
  std::string broke;
  double t = 0;
  for (const auto& c : cases)
    for (int k = 0; k < 50; ++k) {
      t += kDt;
      Vector dx = Vector::Constant(m, c.dx), deta = Vector::Constant(m, c.deta);
      dx(0) = -dx(0);  // not a multiple of a single direction
      est->update(EstimatorInput{t, kDt, deta, dx, deta, dx});
      if (!est->jacobian().allFinite() && broke.empty()) broke = c.name;
    }
  r.verdict(broke.empty(), "finite",
            broke.empty() ? "Â finite after 400 hostile updates (huge, tiny, denormal, NaN, Inf)"
                          : std::string("Â became non-finite on: ") + broke,
            "Â always finite");
}

void check_recovers(const ComponentInfo& info, const Shape& shape, const Options& opt, Reporter& r) {
  // One bad cycle early in a run (a tracker glitch: NaN, Inf, or a 100 η-unit
  // jump), then the same excitation as `converges`: the estimator must still
  // converge — skipping or bounding the bad update, not freezing for good.
  std::mt19937_64 rng(opt.seed * 7919 + 11);
  const PlantSetup su = plant_setup(info, shape, rng);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const Poison poisons[] = {{"NaN δη", 5, false, nan},          {"Inf δη", 5, false, inf},
                            {"NaN δx", 5, true, nan},           {"Inf δx", 5, true, inf},
                            {"spike δη +100", 5, false, 100.0}, {"spike δx +1", 5, true, 1.0}};
  if (!su.is_static) {
    // Recovery means converging again: an estimator that does not converge
    // on clean input is the converges check's finding, not this one's.
    auto clean = fresh(info, su.m, opt);
    if (drive(*clean, su.plants.front(), 40.0, 0.0, rng).time_to_tolerance < 0)
      return r.skip("recovers", "not measured: the estimator does not converge on clean input (see converges)");
  }
  std::string failed;
  double worst = 0.0;
  int runs = 0;
  for (const auto& p : poisons) {
    const Matrix& A = su.plants[static_cast<std::size_t>(runs) % su.plants.size()];
    auto est = fresh(info, su.m, opt);
    Matrix A0;
    if (su.is_static) {
      est->reset(Vector::Zero(su.m), Vector::Zero(su.m));
      A0 = est->jacobian();
    }
    const PlantRun run = drive(*est, A, 40.0, 0.0, rng, p);
    ++runs;
    bool ok = run.finite;
    if (su.is_static)
      ok = ok && est->jacobian() == A0;
    else {
      ok = ok && run.time_to_tolerance >= 0;
      worst = std::max(worst, run.final_rel_error);
    }
    if (!ok && failed.empty())
      failed =
          fmt::format("after one {} at cycle {}: {}", p.name, p.cycle,
                      !run.finite    ? std::string("Â became non-finite")
                      : su.is_static ? std::string("the static Â changed")
                                     : "never converged again (final ‖Â − A‖/‖A‖ = " + num(run.final_rel_error) + ")");
  }
  r.verdict(failed.empty(), "recovers",
            failed.empty()
                ? fmt::format("one NaN, Inf or spike in δη or δx ({} runs), then 40 s of excitation: {}", runs,
                              su.is_static ? std::string("Â stayed as configured")
                                           : "converged every time, worst final ‖Â − A‖/‖A‖ = " + num(worst))
                : failed,
            su.is_static ? std::string("Â unchanged")
                         : fmt::format("converges (≤ {}) after a single bad input", num(kConvergedRelError)));
}

void check_exploring_ends(const ComponentInfo& info, const Shape& shape, const Options& opt, Reporter& r) {
  // The host commands exploring()'s u until it returns false; it has no
  // bound of its own, so the estimator must end the phase. Tried with every
  // choice of every choice parameter (e.g. each exploration method).
  constexpr double kBound = 60.0;  // s of loop time
  const int m = shape.task_dim;
  std::mt19937_64 rng(opt.seed * 7919 + 13);
  const Matrix A = random_plant(m, 0.5, 2.0, rng);
  std::vector<ParamSet> sets;
  for (auto& set : parameter_sets(info, m, opt))
    if (!set.numeric) sets.push_back(std::move(set));
  std::string problem;
  double longest = 0.0;
  int tried = 0;
  for (const auto& set : sets) {
    std::string error;
    auto est = make_as<Estimator>(info, make_context(info, set.params, m, 0, opt.seed), error);
    if (!est) continue;  // a combination the constructor refuses (e.g. needs another key)
    ++tried;
    Vector x = Vector::Zero(m), u = Vector::Zero(m);
    Vector eta = A * x;
    est->reset(eta, x);
    Vector x_prev = x, eta_prev = eta;
    double t = 0.0;
    bool ended = false;
    for (int k = 1; t < kBound; ++k) {
      t = k * kDt;
      u.setZero();
      if (!est->exploring(u)) {
        ended = true;
        break;
      }
      if (!u.allFinite()) {
        problem = fmt::format("{}: exploring() wrote a non-finite u at t = {} s", set.label, num(t));
        break;
      }
      x += u * kDt;
      eta = A * x;
      const Vector deta = eta - eta_prev, dx = x - x_prev;
      est->update(EstimatorInput{t, kDt, eta, x, deta, dx});
      x_prev = x;
      eta_prev = eta;
    }
    if (!problem.empty()) break;
    if (!ended) {
      problem = fmt::format("{}: exploring() still true after {} s of loop time", set.label, num(kBound));
      break;
    }
    longest = std::max(longest, t);
  }
  r.verdict(problem.empty() && tried > 0, "exploring-ends",
            problem.empty() ? fmt::format("exploring() ended within {} s in all {} configurations tried (every "
                                          "choice parameter value)",
                                          num(longest), tried)
                            : problem,
            fmt::format("returns false within {} s of loop time, with a finite u meanwhile", num(kBound)));
}

void check_estimator_no_alloc(const ComponentInfo& info, const Shape& shape, const Options& opt, Reporter& r) {
  if (!allocation_counter_ready(r, "no-alloc")) return;
  const int m = shape.task_dim;
  std::mt19937_64 rng(opt.seed * 7919 + 17);
  const Matrix A = random_plant(m, 0.5, 2.0, rng);
  auto est = fresh(info, m, opt);
  // Everything the loop passes is prepared before counting.
  const int cycles = 600;
  std::vector<Vector> xs, etas;
  for (int k = 0; k <= cycles; ++k) {
    Vector x(m);
    for (int i = 0; i < m; ++i) x(i) = 0.01 * std::sin(2 * M_PI * (0.4 + 0.27 * i) * k * kDt + i);
    xs.push_back(x);
    etas.emplace_back(A * x);
  }
  std::vector<Vector> dxs, detas;
  for (int k = 1; k <= cycles; ++k) {
    dxs.emplace_back(xs[k] - xs[k - 1]);
    detas.emplace_back(etas[k] - etas[k - 1]);
  }
  // Hostile cycles too: the skip path must not allocate either.
  for (int k = 0; k < 3; ++k) {
    detas[300 + static_cast<std::size_t>(k)](0) = std::numeric_limits<double>::quiet_NaN();
    dxs[400 + static_cast<std::size_t>(k)](0) = 0.0 * dxs[0](0);
  }
  dxs[500].setZero();
  Vector u(m), log_buffer(static_cast<Eigen::Index>(est->log_columns().size()));
  est->reset(etas[0], xs[0]);
  double sink = 0.0;
  auto cycle = [&](int k) {
    est->update(EstimatorInput{(k + 1) * kDt, kDt, etas[k + 1], xs[k + 1], detas[k], dxs[k]});
    sink += est->jacobian()(0, 0);
    est->exploring(u);
    est->log_values(log_buffer);
  };
  cycle(0);  // warm-up
  const AllocationCount n = count_allocations(
      [&] {
        for (int k = 1; k < cycles; ++k) cycle(k);
      },
      CountedThreads::Calling);
  asm volatile("" : : "g"(&sink) : "memory");
  report_allocations(r, "no-alloc",
                     fmt::format("{} cycles of update, jacobian, exploring and log_values (NaN and δx = 0 cycles "
                                 "included)",
                                 cycles - 1),
                     n.allocations, n.frees, n.bytes);
}

}  // namespace

std::vector<Check> estimator_checks() {
  return {
      {"converges", "Â converges to A (within 5 %) on three random plants under multi-sine excitation",
       check_estimator_converges},
      {"still-on-zero-dx", "Â does not change while δx = 0, even when δη is not 0", check_still_on_zero_dx},
      {"bounded-noise", "observation noise keeps Â bounded, with excitation and with noise only (robot still)",
       check_bounded_noise},
      {"finite", "Â stays finite after huge, tiny, denormal, NaN and Inf inputs", check_estimator_finite},
      {"recovers", "after a single NaN, Inf or spike input the estimator still converges (not poisoned for good)",
       check_recovers},
      {"exploring-ends", "exploring() returns false within 60 s of loop time for every choice parameter value",
       check_exploring_ends},
      {"no-alloc", "update, jacobian, exploring and log_values make no heap call (malloc level)",
       check_estimator_no_alloc},
  };
}

}  // namespace softservo::conformance::detail
