// Feature checks over the feature's real input space: several point counts
// n (the smallest accepted, the smallest + 1, 5, 8, 13, 32 and 64),
// parameter sets drawn from the declarations, and the configuration
// families that break features (random points and random simple polygons,
// coincident, collinear, isotropic regular polygons, near-degenerate within
// 1e-6 px). Checked: every entry written, finite output, analytic
// ∂η/∂s against central and one-sided differences, determinism, degenerate
// input flagged unless η is smooth there, declared angle coordinates inside
// one period, and no allocation in eval.
#include "kit.hpp"

#include "softservo/angles.hpp"
#include "softservo/conformance/allocation_counter.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

namespace softservo::conformance::detail {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kJacobianTolerance = 1e-4;  // relative, per row of ∂η/∂s
constexpr double kCentralStep = 1e-4;        // px
constexpr double kOneSidedStep = 1e-5;       // px: small enough for the O(h) error, large for rounding
constexpr int kRandomSamples = 20;           // per variant

// One feature instance to check: n points and one parameter set.
struct Variant {
  int n = 0;
  std::string label;  // "n = 3, defaults"
  std::unique_ptr<Feature> f;
  int d = 0;
};

struct Variants {
  std::vector<Variant> built;
  std::vector<std::string> refused;  // parameter sets an accepted n refused at construction
  std::vector<int> ns;               // the point counts accepted
};

// The smallest n and its neighbour (odd and even counts differ for
// features that pair points up, or sample an outline), then counts a
// contour gives (13, 32, 64 points): a feature of many points (a Fourier
// descriptor, a centre line) is checked well past its smallest size.
std::vector<int> counts_to_try(const Shape& shape, const Options& opt) {
  if (opt.points > 0) return {opt.points};
  const int n0 = shape.feature_points;
  std::vector<int> out{n0};
  for (int n : {n0 + 1, 5, 8, 13, 32, 64})
    if (n > out.back()) out.push_back(n);
  return out;
}

Variants make_variants(const ComponentInfo& info, const Shape& shape, const Options& opt) {
  Variants v;
  const std::vector<ParamSet> sets = parameter_sets(info, 0, opt);
  for (int n : counts_to_try(shape, opt)) {
    bool accepted = false;
    for (std::size_t k = 0; k < sets.size(); ++k) {
      std::string error;
      auto f = make_as<Feature>(info, make_context(info, sets[k].params, 0, n, opt.seed), error);
      if (!f) {
        // The first set is the defaults: refusing it means this n is not accepted.
        if (k > 0 && accepted) v.refused.push_back(fmt::format("n = {}, {}: {}", n, sets[k].label, error));
        if (k == 0) break;
        continue;
      }
      accepted = true;
      const int d = f->dimension();
      v.built.push_back({n, fmt::format("n = {}, {}", n, sets[k].label), std::move(f), d});
    }
    if (accepted) v.ns.push_back(n);
  }
  return v;
}

std::string describe_counts(const Variants& v) {
  std::string ns;
  for (int n : v.ns) ns += (ns.empty() ? "" : ", ") + std::to_string(n);
  return fmt::format("{} variants (n = {}; {} parameter sets)", v.built.size(), ns,
                     v.ns.empty() ? 0 : v.built.size() / v.ns.size());
}

struct Eval {
  Vector eta;
  Matrix jac;
  FeatureStatus status = FeatureStatus::Ok;
  bool finite() const { return eta.allFinite() && jac.allFinite(); }
};

Eval eval(const Feature& f, int d, const Vector& s, double fill = kNaN) {
  Eval e;
  e.eta = Vector::Constant(d, fill);
  e.jac = Matrix::Constant(d, s.size(), fill);
  e.status = f.eval(s, e.eta, e.jac);
  return e;
}

// "η[1] = nan" / "∂η/∂s[0, 3] = inf": the first non-finite entry.
std::string first_non_finite(const Eval& e) {
  for (int i = 0; i < e.eta.size(); ++i)
    if (!std::isfinite(e.eta(i))) return fmt::format("η[{}] = {}", i, num(e.eta(i)));
  for (int j = 0; j < e.jac.cols(); ++j)
    for (int i = 0; i < e.jac.rows(); ++i)
      if (!std::isfinite(e.jac(i, j))) return fmt::format("∂η/∂s[{}, {}] = {}", i, j, num(e.jac(i, j)));
  return "all finite";
}

// ---- configuration families ------------------------------------------------

struct Config {
  std::string family;  // "random", "coincident", "collinear", "isotropic", "near-degenerate"
  std::string what;    // e.g. "regular 4-gon"
  Vector s;
};

Vector random_points(int n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(80.0, 560.0), v(60.0, 420.0);
  Vector s(2 * n);
  for (int i = 0; i < n; ++i) {
    s(2 * i) = u(rng);
    s(2 * i + 1) = v(rng);
  }
  return s;
}

// A random simple polygon: n points at sorted random angles about
// (320, 240) on a random smooth closed curve r(φ) = R (1 + Σ_{k≤3} a_k
// cos(kφ + p_k)), R in 80..160 px, a_k up to 0.15, counter-clockwise on
// screen — an outline, as a contour tracker gives one. (A cloud of random
// points is a self-crossing polygon whose signed area nearly cancels at
// large n, so an outline feature — area, moments, Fourier harmonics —
// would rightly call it degenerate.)
Vector random_polygon(int n, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> a(0.0, 2.0 * M_PI), radius(80.0, 160.0), amp(0.0, 0.15);
  const double R = radius(rng);
  double ak[3], pk[3];
  for (int k = 0; k < 3; ++k) {
    ak[k] = amp(rng);
    pk[k] = a(rng);
  }
  std::vector<double> angles(static_cast<std::size_t>(n));
  for (auto& x : angles) x = a(rng);
  std::sort(angles.begin(), angles.end());
  Vector s(2 * n);
  for (int i = 0; i < n; ++i) {
    const double phi = angles[static_cast<std::size_t>(i)];
    double r = 1.0;
    for (int k = 0; k < 3; ++k) r += ak[k] * std::cos((k + 1) * phi + pk[k]);
    s(2 * i) = 320.0 + R * r * std::cos(phi);
    s(2 * i + 1) = 240.0 - R * r * std::sin(phi);
  }
  return s;
}

Vector coincident(int n) {
  Vector s(2 * n);
  for (int i = 0; i < n; ++i) s.segment<2>(2 * i) << 320.0, 240.0;
  return s;
}

Vector collinear(int n) {
  Vector s(2 * n);
  for (int i = 0; i < n; ++i) s.segment<2>(2 * i) << 200.0 + 30.0 * i, 150.0 + 20.0 * i;
  return s;
}

// A regular n-gon about (320, 240), rounded to 2^-20 px so the axis-aligned
// square is exact: its second moments are then exactly isotropic.
Vector polygon(int n, double phase) {
  Vector s(2 * n);
  for (int i = 0; i < n; ++i) {
    const double a = phase + 2.0 * M_PI * i / n;
    s(2 * i) = std::round((320.0 + 64.0 * std::cos(a)) * 1048576.0) / 1048576.0;
    s(2 * i + 1) = std::round((240.0 + 64.0 * std::sin(a)) * 1048576.0) / 1048576.0;
  }
  return s;
}

Vector jitter(Vector s, double size, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-size, size);
  for (int i = 0; i < s.size(); ++i) s(i) += u(rng);
  return s;
}

// Exactly degenerate configurations (every feature may flag them).
std::vector<Config> degenerate_configs(int n) {
  std::vector<Config> out;
  if (n >= 2) out.push_back({"coincident", fmt::format("{} coincident points", n), coincident(n)});
  if (n >= 3) out.push_back({"collinear", fmt::format("{} collinear points", n), collinear(n)});
  return out;
}

// Every family, for the checks that hold everywhere (finite, no allocation).
std::vector<Config> all_configs(int n, std::mt19937_64& rng) {
  std::vector<Config> out;
  out.reserve(16);  // the families below, the degenerate ones included
  for (int k = 0; k < 5; ++k) out.push_back({"random", "random points", random_points(n, rng)});
  if (n >= 3)
    for (int k = 0; k < 2; ++k)
      out.push_back({"random", fmt::format("random simple {}-gon", n), random_polygon(n, rng)});
  for (auto& c : degenerate_configs(n)) out.push_back(std::move(c));
  if (n >= 3) {
    out.push_back({"isotropic", fmt::format("regular {}-gon", n), polygon(n, 0.0)});
    out.push_back({"isotropic", fmt::format("regular {}-gon, rotated", n), polygon(n, 0.3)});
  }
  if (n >= 2)
    out.push_back({"near-degenerate", fmt::format("{} points within 1e-6 px", n), jitter(coincident(n), 1e-6, rng)});
  if (n >= 3)
    out.push_back(
        {"near-degenerate", fmt::format("{} points within 1e-6 px of a line", n), jitter(collinear(n), 1e-6, rng)});
  return out;
}

// ---- differences ------------------------------------------------------------

// Finite differences of η: central with step h, and forward / backward.
struct Differences {
  Matrix central, forward, backward;
};

// The periods the feature declares (softservo/angles.hpp), zeros if none.
Vector declared_periods(const Feature& f, int d) {
  Vector periods = Vector::Zero(d);
  if (const auto* angles = dynamic_cast<const AngleCoordinates*>(&f))
    for (int i = 0; i < d; ++i) periods(i) = angles->period(i);
  return periods;
}

Differences differences(const Feature& f, int d, const Vector& s) {
  Differences out{Matrix(d, s.size()), Matrix(d, s.size()), Matrix(d, s.size())};
  const Vector eta0 = eval(f, d, s).eta;
  // An angle differenced across its seam is the short way round, as the host takes it.
  const Vector periods = declared_periods(f, d);
  const auto diff = [&](const Vector& a, const Vector& b) {
    Vector out_d(d);
    wrapped_difference(a, b, periods, out_d);
    return out_d;
  };
  Vector p = s;
  for (int j = 0; j < s.size(); ++j) {
    p(j) = s(j) + kCentralStep;
    const Vector cp = eval(f, d, p).eta;
    p(j) = s(j) - kCentralStep;
    const Vector cm = eval(f, d, p).eta;
    p(j) = s(j) + kOneSidedStep;
    const Vector fp = eval(f, d, p).eta;
    p(j) = s(j) - kOneSidedStep;
    const Vector bm = eval(f, d, p).eta;
    p(j) = s(j);
    out.central.col(j) = diff(cp, cm) / (2 * kCentralStep);
    out.forward.col(j) = diff(fp, eta0) / kOneSidedStep;
    out.backward.col(j) = diff(eta0, bm) / kOneSidedStep;
  }
  return out;
}

// Worst relative row error between a and b.
double row_error(const Matrix& a, const Matrix& b) {
  double worst = 0.0;
  for (int i = 0; i < a.rows(); ++i) {
    const double scale = std::max(a.row(i).cwiseAbs().maxCoeff(), b.row(i).cwiseAbs().maxCoeff());
    const double err = (a.row(i) - b.row(i)).cwiseAbs().maxCoeff();
    // Rows that are (numerically) constant only need to agree absolutely.
    const double e = scale > 1e-9 ? err / scale : err;
    worst = std::max(worst, std::isnan(e) ? std::numeric_limits<double>::infinity() : e);
  }
  return worst;
}

struct JacobianError {
  double central = 0.0, one_sided = 0.0;
  double worst() const { return std::max(central, one_sided); }
};

JacobianError jacobian_error(const Feature& f, int d, const Vector& s, const Matrix& jac) {
  const Differences fd = differences(f, d, s);
  return {row_error(jac, fd.central), std::max(row_error(jac, fd.forward), row_error(jac, fd.backward))};
}

// Worst Jacobian error of a variant over random configurations in general
// position (non-finite and flagged samples are left out).
struct GeneralPosition {
  JacobianError worst;
  int compared = 0, flagged = 0, non_finite = 0;
};

GeneralPosition general_position(const Variant& v, std::uint64_t seed) {
  std::mt19937_64 rng(seed * 31 + static_cast<std::uint64_t>(v.n));
  GeneralPosition g;
  for (int k = 0; k < kRandomSamples; ++k) {
    // Every other sample a simple polygon (n >= 3): general position for an
    // outline as well as for a cloud of points.
    const Vector s = v.n >= 3 && k % 2 == 1 ? random_polygon(v.n, rng) : random_points(v.n, rng);
    const Eval e = eval(*v.f, v.d, s);
    if (!e.finite()) {
      ++g.non_finite;
      continue;
    }
    if (e.status == FeatureStatus::Degenerate) {
      ++g.flagged;
      continue;
    }
    ++g.compared;
    const JacobianError err = jacobian_error(*v.f, v.d, s, e.jac);
    g.worst.central = std::max(g.worst.central, err.central);
    g.worst.one_sided = std::max(g.worst.one_sided, err.one_sided);
  }
  return g;
}

// ---- the checks ---------------------------------------------------------------

void check_dimension(const ComponentInfo& info, const Shape& shape, const Options& opt, Reporter& r) {
  const Variants vs = make_variants(info, shape, opt);
  std::mt19937_64 rng(opt.seed);
  std::string bad, dims;
  for (const auto& v : vs.built) {
    if (dims.find(fmt::format("n = {}:", v.n)) == std::string::npos)
      dims += fmt::format("{}n = {}: {}", dims.empty() ? "" : ", ", v.n, v.d);
    if (v.d <= 0) {
      bad = fmt::format("dimension() = {} at {}", v.d, v.label);
      break;
    }
    if (v.f->dimension() != v.d) {
      bad = fmt::format("dimension() changed from {} to {} at {}", v.d, v.f->dimension(), v.label);
      break;
    }
    // An entry is unwritten when it keeps the buffer's prefill in two
    // evaluations with different prefills (a NaN written is written: that
    // is the finite check's business).
    const Vector s = random_points(v.n, rng);
    const Eval a = eval(*v.f, v.d, s, 7.0e300), b = eval(*v.f, v.d, s, -5.0e300);
    int eta_missing = 0, jac_missing = 0;
    for (int i = 0; i < v.d; ++i) eta_missing += (a.eta(i) == 7.0e300 && b.eta(i) == -5.0e300) ? 1 : 0;
    for (int i = 0; i < a.jac.size(); ++i)
      jac_missing += (a.jac.data()[i] == 7.0e300 && b.jac.data()[i] == -5.0e300) ? 1 : 0;
    if (eta_missing || jac_missing) {
      bad = fmt::format("at {}: eval left {} of {} η entries and {} of {} ∂η/∂s entries unwritten", v.label,
                        eta_missing, v.d, jac_missing, a.jac.size());
      break;
    }
  }
  std::string refused;
  if (!vs.refused.empty())
    refused =
        fmt::format("; {} parameter sets refused by the constructor, e.g. {}", vs.refused.size(), vs.refused.front());
  r.verdict(bad.empty() && !vs.built.empty(), "dimension",
            bad.empty() ? fmt::format("dimension() {} over {}; every η and ∂η/∂s entry written{}", dims,
                                      describe_counts(vs), refused)
                        : bad,
            "dimension() > 0, constant, and every η and ∂η/∂s entry written");
}

void check_feature_finite(const ComponentInfo& info, const Shape& shape, const Options& opt, Reporter& r) {
  const Variants vs = make_variants(info, shape, opt);
  std::mt19937_64 rng(opt.seed + 17);
  int evaluations = 0, non_finite = 0;
  std::string first;
  for (const auto& v : vs.built)
    for (const auto& c : all_configs(v.n, rng)) {
      ++evaluations;
      const Eval e = eval(*v.f, v.d, c.s);
      if (e.finite()) continue;
      ++non_finite;
      if (first.empty())
        first = fmt::format("{} ({}) at {}: {}{}", c.family, c.what, v.label, first_non_finite(e),
                            e.status == FeatureStatus::Degenerate ? " (flagged degenerate, still non-finite)" : "");
    }
  r.verdict(
      non_finite == 0, "finite",
      non_finite == 0
          ? fmt::format("η and ∂η/∂s finite in all {} evaluations: random, coincident, collinear, isotropic "
                        "and near-degenerate points over {}",
                        evaluations, describe_counts(vs))
          : fmt::format("{} of {} evaluations wrote non-finite output; first: {}", non_finite, evaluations, first),
      "always finite (degenerate input: a finite fallback, flagged)");
}

void check_jacobian(const ComponentInfo& info, const Shape& shape, const Options& opt, Reporter& r) {
  const Variants vs = make_variants(info, shape, opt);
  JacobianError worst;
  std::string worst_at;
  int compared = 0, flagged = 0, non_finite = 0;
  std::string all_flagged;
  for (const auto& v : vs.built) {
    const GeneralPosition g = general_position(v, opt.seed);
    compared += g.compared;
    flagged += g.flagged;
    non_finite += g.non_finite;
    if (g.compared == 0 && g.flagged > 0 && all_flagged.empty()) all_flagged = v.label;
    if (g.compared > 0 && (worst_at.empty() || g.worst.worst() > worst.worst())) {
      worst = g.worst;
      worst_at = v.label;
    }
  }
  const std::string tolerance = fmt::format("≤ {} against central and one-sided differences", num(kJacobianTolerance));
  if (!all_flagged.empty()) {
    r.fail("jacobian",
           fmt::format("all {} random configurations at {} were flagged degenerate", kRandomSamples, all_flagged),
           "valid input in general position is not degenerate");
    return;
  }
  if (compared == 0) {
    r.skip("jacobian",
           fmt::format("no finite random configuration to compare ({} non-finite: see finite)", non_finite));
    return;
  }
  std::string left_out;
  if (flagged || non_finite)
    left_out = fmt::format("; left out: {} flagged degenerate, {} non-finite (see finite)", flagged, non_finite);
  r.verdict(worst.worst() <= kJacobianTolerance, "jacobian",
            fmt::format("max relative |∂η/∂s − differences|: central {}, one-sided {}, worst at {}; {} random "
                        "configurations over {}{}",
                        num(worst.central), num(worst.one_sided), worst_at, compared, describe_counts(vs), left_out),
            tolerance);
}

void check_deterministic(const ComponentInfo& info, const Shape& shape, const Options& opt, Reporter& r) {
  const Variants vs = make_variants(info, shape, opt);
  std::mt19937_64 rng(opt.seed + 5);
  std::string changed;
  int compared = 0;
  for (const auto& v : vs.built) {
    std::vector<Vector> inputs{random_points(v.n, rng)};
    if (v.n >= 3) inputs.push_back(polygon(v.n, 0.0));
    for (const Vector& s : inputs) {
      const Eval a = eval(*v.f, v.d, s);
      eval(*v.f, v.d, random_points(v.n, rng));
      const Eval b = eval(*v.f, v.d, s);
      ++compared;
      const bool same = a.status == b.status && std::memcmp(a.eta.data(), b.eta.data(), sizeof(double) * v.d) == 0 &&
                        std::memcmp(a.jac.data(), b.jac.data(), sizeof(double) * a.jac.size()) == 0;
      if (!same && changed.empty()) changed = v.label;
    }
  }
  r.verdict(changed.empty(), "deterministic",
            changed.empty() ? fmt::format("identical η, ∂η/∂s and status on repeat ({} inputs over {})", compared,
                                          describe_counts(vs))
                            : "output changed on repeat at " + changed,
            "bit-identical output for the same input");
}

void check_degenerate(const ComponentInfo& info, const Shape& shape, const Options& opt, Reporter& r) {
  const Variants vs = make_variants(info, shape, opt);
  const std::string expected =
      "coincident / collinear points flagged Degenerate, unless η is smooth there (no kink: one-sided differences "
      "agree, and ∂η/∂s matches them)";
  int cases = 0, flagged = 0, smooth = 0, non_finite = 0;
  std::string bad;
  for (const auto& v : vs.built) {
    const auto configs = degenerate_configs(v.n);
    if (configs.empty()) continue;
    // Whether ∂η/∂s is right in general position: if not, the jacobian check
    // reports it, and a mismatch here says nothing new.
    const bool jacobian_sound = general_position(v, opt.seed).worst.worst() <= kJacobianTolerance;
    for (const auto& c : configs) {
      ++cases;
      const Eval e = eval(*v.f, v.d, c.s);
      if (!e.finite()) {
        ++non_finite;  // the finite check's finding
        continue;
      }
      if (e.status == FeatureStatus::Degenerate) {
        ++flagged;
        continue;
      }
      const Differences fd = differences(*v.f, v.d, c.s);
      const double kink = row_error(fd.forward, fd.backward);
      const double mismatch =
          std::max({row_error(e.jac, fd.central), row_error(e.jac, fd.forward), row_error(e.jac, fd.backward)});
      if (kink > kJacobianTolerance) {
        if (bad.empty())
          bad = fmt::format(
              "{} at {} reported Ok, but η has a kink there: forward and backward differences "
              "differ by {} (relative); flag it Degenerate",
              c.what, v.label, num(kink));
      } else if (jacobian_sound && mismatch > kJacobianTolerance) {
        if (bad.empty())
          bad = fmt::format(
              "{} at {} reported Ok, but ∂η/∂s is wrong there (error {} against differences); "
              "flag it Degenerate or fix ∂η/∂s",
              c.what, v.label, num(mismatch));
      } else {
        ++smooth;
      }
    }
  }
  if (cases == 0) {
    r.skip("degenerate", "not applicable: a feature of 1 point has no degenerate configuration");
    return;
  }
  r.verdict(bad.empty(), "degenerate",
            bad.empty() ? fmt::format("{} degenerate cases over {}: {} flagged, {} reported Ok and smooth there{}",
                                      cases, describe_counts(vs), flagged, smooth,
                                      non_finite ? fmt::format(", {} non-finite (see finite)", non_finite) : "")
                        : bad,
            expected);
}

// A coordinate declared an angle of period P must stay inside one period,
// or the host's wrapped difference (softservo/angles.hpp) misreads it: every
// value over every family within a window of width P, and for P = 2π the
// window (−π, π] itself. A period is finite and not negative.
void check_angles(const ComponentInfo& info, const Shape& shape, const Options& opt, Reporter& r) {
  const Variants vs = make_variants(info, shape, opt);
  std::mt19937_64 rng(opt.seed + 29);
  int declared = 0, evaluations = 0;
  std::string bad;
  for (const auto& v : vs.built) {
    if (!bad.empty()) break;
    const auto* angles = dynamic_cast<const AngleCoordinates*>(v.f.get());
    if (!angles) continue;
    const Vector periods = declared_periods(*v.f, v.d);
    for (int i = 0; i < v.d && bad.empty(); ++i)
      if (!std::isfinite(periods(i)) || periods(i) < 0.0)
        bad = fmt::format("η[{}] declares period {} at {}: a period is 0 or positive", i, num(periods(i)), v.label);
    if (!bad.empty()) break;
    if ((periods.array() > 0.0).any()) ++declared;
    Vector lo = Vector::Constant(v.d, std::numeric_limits<double>::infinity()), hi = -lo;
    std::vector<Config> configs = all_configs(v.n, rng);
    for (int k = 0; k < kRandomSamples; ++k) configs.push_back({"random", "random points", random_points(v.n, rng)});
    for (const auto& c : configs) {
      const Eval e = eval(*v.f, v.d, c.s);
      ++evaluations;
      for (int i = 0; i < v.d && bad.empty(); ++i) {
        const double P = periods(i), eta = e.eta(i);
        if (!(P > 0.0) || !std::isfinite(eta)) continue;
        lo(i) = std::min(lo(i), eta);
        hi(i) = std::max(hi(i), eta);
        if (std::fabs(P - 2.0 * M_PI) < 1e-12 && !(eta > -M_PI && eta <= M_PI))
          bad = fmt::format("η[{}] = {} for {} ({}) at {}, declared an angle of period 2π: outside (−π, π]", i,
                            num(eta), c.family, c.what, v.label);
        else if (hi(i) - lo(i) > P * (1.0 + 1e-12))
          bad = fmt::format("η[{}] spans [{}, {}] at {}, more than its declared period {}", i, num(lo(i)), num(hi(i)),
                            v.label, num(P));
      }
      if (!bad.empty()) break;
    }
  }
  if (!bad.empty()) return r.fail("angles", bad, "a declared angle coordinate stays inside one period");
  if (declared == 0) return r.skip("angles", "not applicable: declares no angle coordinates (softservo/angles.hpp)");
  r.pass("angles",
         fmt::format("declared angle coordinates inside one period in {} evaluations over {}", evaluations,
                     describe_counts(vs)),
         "a declared angle coordinate stays inside one period");
}

void check_feature_no_alloc(const ComponentInfo& info, const Shape& shape, const Options& opt, Reporter& r) {
  if (!allocation_counter_ready(r, "no-alloc")) return;
  const Variants vs = make_variants(info, shape, opt);
  std::mt19937_64 rng(opt.seed + 23);
  long calls = 0;
  for (const auto& v : vs.built) {
    const auto configs = all_configs(v.n, rng);
    Vector eta(v.d);
    Matrix jac(v.d, 2 * v.n);
    Vector log_buffer(static_cast<Eigen::Index>(v.f->log_columns().size()));
    v.f->eval(configs.front().s, eta, jac);  // warm-up: first-use statics
    v.f->log_values(log_buffer);
    const AllocationCount n = count_allocations(
        [&] {
          for (const auto& c : configs) v.f->eval(c.s, eta, jac);
          v.f->log_values(log_buffer);
        },
        CountedThreads::Calling);
    calls += static_cast<long>(configs.size()) + 1;
    if (n.total() > 0) {
      report_allocations(r, "no-alloc", fmt::format("{} eval calls and log_values at {}", configs.size(), v.label),
                         n.allocations, n.frees, n.bytes);
      return;
    }
  }
  report_allocations(r, "no-alloc",
                     fmt::format("{} eval and log_values calls (every family) over {}", calls, describe_counts(vs)), 0,
                     0, 0);
}

}  // namespace

std::vector<Check> feature_checks() {
  return {
      {"dimension",
       "dimension() is positive and constant, and eval writes every η and ∂η/∂s entry, at every n and "
       "parameter set",
       check_dimension},
      {"finite",
       "η and ∂η/∂s are finite for random, coincident, collinear, isotropic (regular polygons) and "
       "near-degenerate (1e-6 px) points, at every n and parameter set",
       check_feature_finite},
      {"jacobian",
       "the analytic ∂η/∂s matches central and one-sided differences in general position, at every n "
       "and parameter set",
       check_jacobian},
      {"deterministic", "the same input gives bit-identical output, whatever was evaluated in between",
       check_deterministic},
      {"degenerate",
       "coincident and collinear input is flagged Degenerate unless η is smooth there (a kink that a "
       "central difference cannot see is caught by one-sided ones)",
       check_degenerate},
      {"angles",
       "a coordinate declared an angle (softservo/angles.hpp) stays inside one period: (−π, π] for 2π, a window "
       "of width P for period P, over every family, n and parameter set",
       check_angles},
      {"no-alloc", "eval and log_values make no heap call (malloc level), for every family, n and parameter set",
       check_feature_no_alloc},
  };
}

}  // namespace softservo::conformance::detail
