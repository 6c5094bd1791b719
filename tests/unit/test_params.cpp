// ParamSpec's checks and rendering, through the deprecated factories and
// getters: a plugin written for them must still build, load and read its
// values (the settings struct is the way now, tests/unit/test_settings.cpp).
#include "softservo/params.hpp"

#include <doctest/doctest.h>

#pragma GCC diagnostic ignored "-Wdeprecated-declarations"

using namespace softservo;

TEST_CASE("ParamSpec::check reports type, range, set and size errors") {
  auto gain = ParamSpec::number("gain").def(0.01).range_open_closed(0.0, 1.0);
  CHECK(gain.check(Value(0.5)).empty());
  CHECK(gain.check(Value(std::int64_t{1})).empty());
  CHECK(gain.check(Value(1.5)) == "must be in (0.0, 1.0], got 1.5");
  CHECK(gain.check(Value(0.0)) == "must be in (0.0, 1.0], got 0.0");
  CHECK(gain.check(Value(std::string("x"))).find("must be of type float") == 0);

  auto mode = ParamSpec::text("initial").def("identity").one_of({"identity", "random"});
  CHECK(mode.check(Value(std::string("random"))).empty());
  CHECK(mode.check(Value(std::string("rand"))) == "must be one of: identity, random, got \"rand\"");

  auto center = ParamSpec::numbers("center").size(2);
  CHECK(center.check(Value(Doubles{1, 2})).empty());
  CHECK(center.check(Value(Doubles{1})) == "must have 2 elements, got 1");

  auto rows = ParamSpec::matrix("B");
  CHECK(rows.check(Value(Rows{{1, 2}, {3}})) == "must have rows of equal length");
}

TEST_CASE("values render as TOML") {
  CHECK(to_string(Value(0.01)) == "0.01");
  CHECK(to_string(Value(2.0)) == "2.0");
  CHECK(to_string(Value(Doubles{1.0, 2.5})) == "[1.0, 2.5]");
  CHECK(to_string(Value(Rows{{1.0, 0.0}, {0.0, 1.0}})) == "[[1.0, 0.0], [0.0, 1.0]]");
  CHECK(to_string(Value(std::string("a\"b"))) == "\"a\\\"b\"");
}

TEST_CASE("Params getters convert integers and scalars, and name what is missing") {
  Params p;
  p.set("n", std::int64_t{3});
  p.set("v", Ints{1, 2});
  CHECK(p.get_double("n") == 3.0);
  CHECK(p.get_doubles("v") == Doubles{1.0, 2.0});
  CHECK_THROWS_WITH_AS(p.get_double("absent"), "parameter 'absent' has no value", ConfigError);
}
