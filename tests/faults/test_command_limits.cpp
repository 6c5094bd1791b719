// Property checks of every velocity limit a command passes through — the
// SDK's scale_into_limits, each law's VelocityLimit, and the host's safety
// layer (velocity limit and acceleration ramp): over many random commands and
// limits, every |u_i| <= vmax_i and every |Δu_i| <= amax_i·δt hold exactly,
// as doubles, the way a robot server checks them (a robot server once saw 33 of
// 750 VELOCITY messages carry 50.00000000000001 against a limit of 50).
#include "controllers/velocity_limit.hpp"
#include "run/pipeline.hpp"
#include "run/safety.hpp"

#include <softservo/linalg.hpp>

#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <limits>
#include <random>

using namespace softservo;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Magnitudes over many decades, both signs, and the round numbers people
// write as limits (50, 0.1, 1e-3).
struct RandomCommands {
  std::mt19937_64 rng{20261216};
  double magnitude() {
    std::uniform_real_distribution<double> exponent(-6.0, 6.0);
    return std::pow(10.0, exponent(rng)) * std::uniform_real_distribution<double>(0.5, 1.0)(rng);
  }
  double value() { return (rng() & 1 ? 1.0 : -1.0) * magnitude(); }
  double limit() {
    switch (rng() % 6) {
      case 0:
        return 50.0;
      case 1:
        return 0.1;
      case 2:
        return 1e-3;
      case 3:
        return kInf;
      default:
        return magnitude();
    }
  }
  int dim() { return 1 + static_cast<int>(rng() % 6); }
  Vector vector(int m) {
    Vector v(m);
    for (int i = 0; i < m; ++i) v(i) = value();
    return v;
  }
  Vector limits(int m) {
    Vector v(m);
    for (int i = 0; i < m; ++i) v(i) = limit();
    return v;
  }
};

bool inside(VectorCRef u, VectorCRef limit) {
  for (Eigen::Index i = 0; i < u.size(); ++i)
    if (!(std::abs(u(i)) <= limit(i))) return false;
  return true;
}

}  // namespace

TEST_CASE("scale_into_limits: every |u_i| <= limit_i exactly, the direction kept, where u *= vmax/|u| overshoots") {
  RandomCommands gen;
  long cases = 0, naive_overshoots = 0, scaled = 0;
  for (int trial = 0; trial < 200000; ++trial) {
    const int m = gen.dim();
    const Vector u0 = gen.vector(m), limit = gen.limits(m);
    Vector u = u0;
    const double kappa = scale_into_limits(u, limit);
    ++cases;
    if (!inside(u, limit)) {
      FAIL_CHECK("u = " << u.transpose() << " above " << limit.transpose());
      break;
    }
    if (kappa < 1.0) {
      ++scaled;
      // The direction: u = κ·u0 up to the one-ulp clamp.
      for (int i = 0; i < m; ++i) REQUIRE(std::abs(u(i) - kappa * u0(i)) <= 4e-16 * std::abs(u0(i)) * kappa + 1e-300);
      // What the code before this fix did: u *= κ, nothing else.
      const Vector naive = u0 * kappa;
      if (!inside(naive, limit)) ++naive_overshoots;
    } else {
      REQUIRE(u == u0);  // inside already: untouched
    }
  }
  MESSAGE(cases << " random commands, " << scaled << " scaled; the plain product overshot in " << naive_overshoots);
  CHECK(scaled > cases / 4);
  CHECK(naive_overshoots > 0);  // the defect is real in this sample, so the check above can fail
}

TEST_CASE("scale_into_limits: the reported case, a zero limit, and coordinates without a limit") {
  // 50 against 50 after scaling a command that is not a round multiple.
  Vector u(2), limit(2);
  long overshoots = 0;
  for (double a = 50.1; a < 400; a += 0.37) {
    u << a, -0.3 * a;
    limit << 50.0, 50.0;
    if (u(0) * (50.0 / a) > 50.0) ++overshoots;
    scale_into_limits(u, limit);
    REQUIRE(u(0) <= 50.0);
    REQUIRE(std::abs(u(1)) <= 50.0);
  }
  MESSAGE(overshoots << " of these commands give 50.00000000000001 with the plain product");
  u << 3.0, 1.0;
  limit << 0.0, kInf;
  CHECK(scale_into_limits(u, limit) == 0.0);
  CHECK(u.isZero());
  Vector three(3);
  three << 100.0, 1.0, 7.0;
  Vector one(1);
  one << 10.0;
  CHECK(scale_into_limits(three, one) == doctest::Approx(0.1));
  CHECK(three(0) == 10.0);
  CHECK(three(2) == doctest::Approx(0.7));
}

TEST_CASE("VelocityLimit (every law's own limit): |u_i| <= u_max,i exactly; 0 means no limit") {
  RandomCommands gen;
  for (int trial = 0; trial < 50000; ++trial) {
    const int m = gen.dim();
    Vector limits = gen.limits(m);
    for (int i = 0; i < m; ++i)
      if (std::isinf(limits(i)) || gen.rng() % 5 == 0) limits(i) = 0.0;  // the laws' "none"
    const controllers::VelocityLimit limit(limits);
    Vector u = gen.vector(m);
    const Vector u0 = u;
    const double kappa = limit.apply(u);
    REQUIRE(kappa > 0.0);
    REQUIRE(kappa <= 1.0);
    for (int i = 0; i < m; ++i) {
      if (limits(i) > 0) REQUIRE(std::abs(u(i)) <= limits(i));
      if (kappa == 1.0) REQUIRE(u(i) == u0(i));
    }
  }
}

TEST_CASE("safety layer: velocity limit and acceleration ramp hold exactly over random command sequences") {
  RandomCommands gen;
  long limited_cycles = 0, cycles = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const int m = gen.dim();
    host::SafetySettings s;
    const Vector vmax = gen.limits(m), amax = gen.limits(m);
    s.max_velocity.assign(vmax.data(), vmax.data() + m);
    s.max_acceleration.assign(amax.data(), amax.data() + m);
    const double dt = std::array<double, 4>{0.004, 0.001, 0.01, 1.0 / 3.0}[gen.rng() % 4];
    host::SafetyLayer safety;
    safety.configure(s, m, {}, dt);
    Vector prev = Vector::Zero(m);
    for (int k = 0; k < 40; ++k) {
      Vector u = gen.vector(m);
      bool limited = false;
      REQUIRE(safety.limit_command(u, limited));
      ++cycles;
      if (limited) ++limited_cycles;
      for (int i = 0; i < m; ++i) {
        INFO("vmax " << vmax(i) << ", amax " << amax(i) << ", dt " << dt << ", prev " << prev(i) << ", u " << u(i));
        REQUIRE(std::abs(u(i)) <= vmax(i));
        REQUIRE(std::abs(u(i) - prev(i)) <= amax(i) * dt);
      }
      // Sometimes a hold (zero sent), as the loop does after a fault or while
      // points are invalid.
      if (gen.rng() % 10 == 0) u.setZero();
      safety.sent(u);
      prev = u;
    }
  }
  MESSAGE(cycles << " cycles, " << limited_cycles << " limited");
  CHECK(limited_cycles > cycles / 4);
}

TEST_CASE("safety layer: a non-finite command is a fault, never limited into a number") {
  host::SafetySettings s;
  s.max_velocity = {50.0};
  host::SafetyLayer safety;
  safety.configure(s, 2, {}, 0.004);
  Vector u(2);
  bool limited = false;
  for (double bad : {std::nan(""), kInf, -kInf}) {
    u << 1.0, bad;
    CHECK_FALSE(safety.limit_command(u, limited));
  }
}
