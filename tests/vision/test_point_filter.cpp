// The low-pass filter on s: its lag bound at the default cut-off, its
// frequency response, and how it treats invalid points.
#include "run/point_filter.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <numbers>

using softservo::PointSet;
using softservo::host::PointFilter;

namespace {
// Feeds a ramp of slope 1 px per period into one coordinate and returns how
// many periods the output trails it by once the transient has died.
double ramp_lag(PointFilter& f) {
  PointSet s(1);
  f.reset(1);
  double lag = 0;
  for (int k = 0; k < 2000; ++k) {
    s.uv << k, 0;
    s.valid[0] = 1;
    f.apply(s);
    lag = k - s.uv[0];
  }
  return lag;
}
}  // namespace

TEST_CASE("default cut-off: at most one period of lag, whatever the period") {
  for (double period : {0.001, 0.004, 1.0 / 30, 0.1}) {
    PointFilter f(period);
    INFO("period ", period);
    CHECK(f.cutoff() == doctest::Approx(std::log(2.0) / (2 * std::numbers::pi * period)));
    CHECK(f.alpha() == doctest::Approx(0.5));
    const double lag = ramp_lag(f);
    CHECK(lag <= 1.0 + 1e-9);
    CHECK(lag == doctest::Approx(f.lag_periods()).epsilon(1e-9));
  }
  // The paper's 4 ms period: 27.6 Hz.
  CHECK(PointFilter(0.004).cutoff() == doctest::Approx(27.58).epsilon(1e-3));
}

TEST_CASE("a lower cut-off lags more, as documented; a higher one less") {
  PointFilter low(0.004, 5.0), high(0.004, 60.0);
  const double lag_low = ramp_lag(low), lag_high = ramp_lag(high);
  CHECK(lag_low == doctest::Approx(1.0 / (std::exp(2 * std::numbers::pi * 5.0 * 0.004) - 1)).epsilon(1e-6));
  CHECK(lag_low > 1.0);
  CHECK(lag_high < 1.0);
}

TEST_CASE("the filter attenuates as its transfer function says, -3 dB at cutoff_3db()") {
  const double period = 0.004;
  PointFilter f(period);
  auto gain = [&](double hz) {
    f.reset(1);
    PointSet s(1);
    double peak = 0;
    for (int k = 0; k < 20000; ++k) {
      s.uv << std::sin(2 * std::numbers::pi * hz * k * period), 0;
      f.apply(s);
      if (k > 10000) peak = std::max(peak, std::abs(s.uv[0]));
    }
    return peak;
  };
  CHECK(gain(f.cutoff_3db()) == doctest::Approx(1 / std::sqrt(2.0)).epsilon(0.01));
  CHECK(gain(1.0) > 0.99);   // slow motion passes
  CHECK(gain(100.0) < 0.5);  // pixel jitter near Nyquist is cut
}

TEST_CASE("noise: the variance of white noise drops to alpha/(2-alpha)") {
  PointFilter f(0.004);
  PointSet s(1);
  f.reset(1);
  std::uint64_t state = 12345;
  auto uniform = [&] {  // small LCG: deterministic, no <random> distribution differences
    state = state * 6364136223846793005ull + 1442695040888963407ull;
    return (state >> 11) * (1.0 / 9007199254740992.0) - 0.5;
  };
  double in = 0, out = 0;
  const int n = 200000;
  for (int k = 0; k < n; ++k) {
    const double x = uniform();
    s.uv << x, 0;
    f.apply(s);
    in += x * x, out += s.uv[0] * s.uv[0];
  }
  CHECK(out / in == doctest::Approx(f.alpha() / (2 - f.alpha())).epsilon(0.02));
}

TEST_CASE("invalid points: not filtered, and restart from their first valid measurement") {
  PointFilter f(0.004);
  PointSet s(2);
  f.reset(2);
  s.uv << 10, 10, 100, 100;
  f.apply(s);
  s.uv << 20, 20, 200, 200;
  f.apply(s);
  CHECK(s.uv[0] == doctest::Approx(15));
  CHECK(s.uv[2] == doctest::Approx(150));
  // Point 1 lost: its garbage coordinates are left as they are and marked invalid.
  s.uv << 20, 20, -5, -5;
  s.valid[1] = 0;
  f.apply(s);
  CHECK(s.valid[1] == 0);
  CHECK(s.uv[2] == -5);
  // Back: it starts from the new measurement, not blended with 150.
  s.uv << 20, 20, 300, 300;
  s.valid[1] = 1;
  f.apply(s);
  CHECK(s.uv[2] == doctest::Approx(300));
  CHECK(s.uv[0] == doctest::Approx(18.75));  // point 0 went on filtering
}

TEST_CASE("a bad period is refused") { CHECK_THROWS(PointFilter(0.0)); }
