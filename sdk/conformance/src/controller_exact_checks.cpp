#include "controller_exact_checks.hpp"

#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <thread>

namespace softservo::conformance::detail {

namespace {

Params with_limit(const ParamSpec& spec, Params p, double limit, int m) {
  if (spec.type() == ParamType::Double)
    p.set(spec.name(), limit);
  else
    p.set(spec.name(), Doubles(spec.size() > 0 ? static_cast<std::size_t>(spec.size())
                                               : (spec.scalar_ok() ? 1u : static_cast<std::size_t>(m)),
                               limit));
  return p;
}

Vector random_direction(int m, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Vector e(m);
  for (int i = 0; i < m; ++i) e(i) = g(rng);
  return e.normalized();
}

// One trial: a law limited to L, 10 open-loop updates at a fixed Δη.
void one_trial(Controller& law, double L, const Matrix& A, const Vector& e, LimitTrials& t) {
  const int m = static_cast<int>(A.rows());
  law.reset(m);
  ControlOutput out(m);
  const Vector x = Vector::Zero(m);
  for (int k = 0; k < 10; ++k) {
    law.update(ControlInput{k * kDt, kDt, e, e, x, A}, out);
    ++t.updates;
    const double peak = out.u.cwiseAbs().maxCoeff();
    if (peak == L) ++t.limited;
    if (!(peak <= L)) {
      ++t.over;
      const double excess = std::isfinite(peak) ? (peak - L) / L : INFINITY;
      const double ulps = (peak - L) / (std::nextafter(L, INFINITY) - L);
      if (t.first.empty())
        t.first = ulps < 1e3
                      ? fmt::format("limit {:.17g}: max |u_i| = {:.17g} ({} ulp over)", L, peak, std::llround(ulps))
                      : fmt::format("limit {}: max |u_i| = {}", num(L), num(peak));
      t.worst_excess = std::max(t.worst_excess, excess);
    }
  }
}

}  // namespace

LimitTrials velocity_limit_trials(const ComponentInfo& info, const ParamSpec& spec, const Params& defaults, int m,
                                  const Options& opt) {
  LimitTrials t;
  std::mt19937_64 rng(opt.seed * 7919 + 3);
  std::uniform_real_distribution<double> log_limit(std::log(0.011), std::log(7.3)),
      log_size(std::log(0.3), std::log(3e3));
  for (; t.trials < 300; ++t.trials) {
    const double L = std::exp(log_limit(rng));  // almost surely not a power of two
    std::string error;
    auto law = make_as<Controller>(info, make_context(info, with_limit(spec, defaults, L, m), m, 0, opt.seed), error);
    if (!law) {
      t.error = fmt::format("does not construct with max_velocity = {}: {}", num(L), error);
      return t;
    }
    const Matrix A = random_plant(m, 0.3, 3.0, rng);
    one_trial(*law, L, A, random_direction(m, rng) * std::exp(log_size(rng)) * L, t);
  }
  return t;
}

std::string describe(const LimitTrials& t) {
  if (!t.error.empty()) return t.error;
  return fmt::format("{} random limits in [0.011, 7.3], {} updates ({} at the limit): {} over it{}", t.trials,
                     t.updates, t.limited, t.over, t.over ? " — first: " + t.first : std::string());
}

namespace {

// A closed loop on one plant from one start; every output kept.
struct Trace {
  std::vector<double> values;  // u, p, H of every cycle, in order
};

Trace closed_loop(Controller& law, const Matrix& A, const Vector& e0, bool pause) {
  const int m = static_cast<int>(A.rows());
  law.reset(m);
  ControlOutput out(m);
  Vector eta = e0, x = Vector::Zero(m);
  Trace tr;
  for (int k = 0; k < 300; ++k) {
    law.update(ControlInput{k * kDt, kDt, eta, eta, x, A}, out);
    for (int i = 0; i < m; ++i) tr.values.push_back(out.u(i));
    for (int i = 0; i < out.p.size(); ++i) tr.values.push_back(out.p(i));
    tr.values.push_back(out.energy);
    eta += A * out.u * kDt;
    x += out.u * kDt;
    // Wall time that differs between the runs: a law that reads a clock
    // instead of in.t / in.dt shows it.
    if (pause && k % 30 == 0) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return tr;
}

// The first index where two traces differ bit for bit, or -1.
long first_difference(const Trace& a, const Trace& b) {
  if (a.values.size() != b.values.size()) return 0;
  for (std::size_t i = 0; i < a.values.size(); ++i)
    if (std::bit_cast<std::uint64_t>(a.values[i]) != std::bit_cast<std::uint64_t>(b.values[i]))
      return static_cast<long>(i);
  return -1;
}

}  // namespace

void check_controller_deterministic(const ComponentInfo& info, const Shape& shape, const Options& opt, Reporter& r) {
  const int m = shape.task_dim;
  const Params p = configured_params(info, m, opt);
  std::string error;
  auto first = make_as<Controller>(info, make_context(info, p, m, 0, opt.seed), error);
  auto second = first ? make_as<Controller>(info, make_context(info, p, m, 0, opt.seed), error) : nullptr;
  if (!first || !second) throw Error("does not construct any more: " + error);
  std::mt19937_64 rng(opt.seed * 31 + 5);
  const Matrix A = random_plant(m, 0.5, 2.0, rng);
  const Vector e0 = random_direction(m, rng) * 10.0;
  const Trace a = closed_loop(*first, A, e0, false);
  const Trace again = closed_loop(*first, A, e0, true);  // after reset(), with pauses
  const Trace other = closed_loop(*second, A, e0, true);
  const long d1 = first_difference(a, again), d2 = first_difference(a, other);
  const long per_cycle = 2L * m + 1;
  r.verdict(d1 < 0 && d2 < 0, "deterministic",
            d1 < 0 && d2 < 0 ? "300 closed-loop cycles three times (reset, a second instance, wall-time pauses): "
                               "u, p and H bit-identical"
            : d1 >= 0 ? fmt::format("after reset() the same inputs gave another output at cycle {}", d1 / per_cycle)
                      : fmt::format("a second instance gave another output at cycle {}", d2 / per_cycle),
            "bit-identical u, p, H for the same inputs after reset() and in a new instance (use in.t and in.dt, "
            "not a clock)");
}

}  // namespace softservo::conformance::detail
