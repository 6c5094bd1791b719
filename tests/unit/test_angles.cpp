// wrapped_difference (softservo/angles.hpp): an angle's difference the short
// way round, at the seam and around it, for each period a feature declares.
#include <doctest/doctest.h>

#include <softservo/angles.hpp>

#include <cmath>

using softservo::Vector;
using softservo::wrapped_difference;

TEST_CASE("a difference across the ±π seam is the short way round") {
  // The beam's angle at a camera rolled by 170°: η = −2.967, η* = +3.045.
  CHECK(wrapped_difference(-2.967, 3.045, 2 * M_PI) == doctest::Approx(-2.967 - 3.045 + 2 * M_PI));
  CHECK(wrapped_difference(3.045, -2.967, 2 * M_PI) == doctest::Approx(3.045 + 2.967 - 2 * M_PI));
  // just either side of the seam
  CHECK(wrapped_difference(M_PI - 1e-9, -M_PI + 1e-9, 2 * M_PI) == doctest::Approx(-2e-9).epsilon(1e-3));
  CHECK(wrapped_difference(-M_PI + 1e-9, M_PI - 1e-9, 2 * M_PI) == doctest::Approx(2e-9).epsilon(1e-3));
}

TEST_CASE("the wrapped difference lies in (−P/2, P/2], for every period") {
  for (const double period : {2 * M_PI, M_PI, 360.0, 1.0}) {
    CAPTURE(period);
    const double half = period / 2;
    for (double a = -3 * period; a <= 3 * period; a += period / 37)
      for (double b = -2 * period; b <= 2 * period; b += period / 23) {
        const double d = wrapped_difference(a, b, period);
        CHECK(d > -half);
        CHECK(d <= half);
        // the same angle: a − b − d is a whole number of periods
        const double turns = (a - b - d) / period;
        CHECK(turns == doctest::Approx(std::round(turns)).epsilon(1e-9));
      }
    // exactly half a period: +P/2, never −P/2
    CHECK(wrapped_difference(half, 0.0, period) == doctest::Approx(half));
    CHECK(wrapped_difference(-half, 0.0, period) == doctest::Approx(half));
  }
}

TEST_CASE("no period: the plain difference, bit for bit") {
  for (const double a : {1e9, -3.5, 7.25, 0.1 + 0.2})
    for (const double b : {-1e9, 12.0, 0.3}) {
      CHECK(wrapped_difference(a, b, 0.0) == a - b);
      CHECK(wrapped_difference(a, b, 0.0) == a - b);
    }
  // inside the interval an angle's difference is also exactly a − b
  CHECK(wrapped_difference(0.3, 0.1, 2 * M_PI) == 0.3 - 0.1);
}

TEST_CASE("vectors: each coordinate by its own period; empty periods mean none") {
  Vector a(3), b(3), periods(3), out(3);
  a << 3.0, 3.0, 100.0;
  b << -3.0, -3.0, -100.0;
  periods << 2 * M_PI, 0.0, 0.0;
  wrapped_difference(a, b, periods, out);
  CHECK(out(0) == doctest::Approx(6.0 - 2 * M_PI));
  CHECK(out(1) == 6.0);
  CHECK(out(2) == 200.0);
  wrapped_difference(a, b, Vector(), out);
  CHECK(out(0) == 6.0);
  // out may alias a
  wrapped_difference(a, b, periods, a);
  CHECK(a(0) == doctest::Approx(6.0 - 2 * M_PI));
}
