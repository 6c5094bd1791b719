#include "softservo/settings.hpp"

#include <doctest/doctest.h>

using namespace softservo;

namespace {

struct Sample {
  double gain = 0;
  int count = 0;
  bool on = false;
  std::string mode;
  Doubles center;
  PerCoordinate limit;
  std::vector<int> points;
  Strings names;
  Rows matrix;
  std::optional<double> scale;
  std::optional<Doubles> box;

  static const SettingsSpec<Sample>& spec() {
    static const auto s = [] {
      SettingsSpec<Sample> s;
      s.field("gain", &Sample::gain).def(0.01).range_open_closed(0, 1).doc("g");
      s.field("count", &Sample::count).def(std::int64_t{3}).at_least(0).doc("n");
      s.field("on", &Sample::on).def(true).doc("b");
      s.field("mode", &Sample::mode).def("a").one_of({"a", "b"}).doc("m");
      s.field("center", &Sample::center).def(Doubles{1, 2}).size(2).doc("c");
      s.field("limit", &Sample::limit).def(Doubles{20.0}).above(0).doc("r");
      s.field("points", &Sample::points).def(Ints{0, 1}).at_least(0).doc("p");
      s.field("names", &Sample::names).def(Strings{"x"}).doc("s");
      s.field("matrix", &Sample::matrix).def(Rows{{1, 0}, {0, 1}}).doc("A");
      s.field("scale", &Sample::scale).above(0).doc("optional");
      s.field("box", &Sample::box).doc("optional array");
      return s;
    }();
    return s;
  }
};

Params defaults() {
  Params p;
  for (const auto& spec : Sample::spec().params())
    if (spec.default_value()) p.set(spec.name(), *spec.default_value());
  return p;
}

}  // namespace

TEST_CASE("a settings struct declares each parameter once, typed by its member") {
  const auto& specs = Sample::spec().params();
  REQUIRE(specs.size() == 11);
  CHECK(specs[0].name() == "gain");
  CHECK(specs[0].type() == ParamType::Double);
  CHECK(specs[1].type() == ParamType::Int);
  CHECK(specs[2].type() == ParamType::Bool);
  CHECK(specs[3].type() == ParamType::String);
  CHECK(specs[4].type() == ParamType::Doubles);
  CHECK(specs[5].type() == ParamType::Doubles);
  CHECK(specs[5].per_coordinate());
  CHECK(specs[5].scalar_ok());
  CHECK_FALSE(specs[4].per_coordinate());
  CHECK(specs[6].type() == ParamType::Ints);
  CHECK(specs[7].type() == ParamType::Strings);
  CHECK(specs[8].type() == ParamType::Matrix);
  CHECK(specs[9].presence() == ParamSpec::Presence::Optional);
  CHECK(specs[9].type() == ParamType::Double);
  CHECK(specs[10].presence() == ParamSpec::Presence::Optional);
  CHECK(specs[0].describe_range() == "(0.0, 1.0]");
}

TEST_CASE("Params::as reads every member; absent optional keys are nullopt") {
  Params p = defaults();
  p.set("gain", 0.5);
  p.set("count", std::int64_t{7});
  p.set("box", Doubles{-1, 1});
  const auto s = p.as<Sample>();
  CHECK(s.gain == 0.5);
  CHECK(s.count == 7);
  CHECK(s.on);
  CHECK(s.mode == "a");
  CHECK(s.center == Doubles{1, 2});
  CHECK(s.limit.values == Doubles{20.0});
  CHECK(s.points == std::vector<int>{0, 1});
  CHECK(s.names == Strings{"x"});
  CHECK(s.matrix == Rows{{1, 0}, {0, 1}});
  CHECK_FALSE(s.scale.has_value());
  REQUIRE(s.box.has_value());
  CHECK(*s.box == Doubles{-1, 1});
}

TEST_CASE("an integer that does not fit its member is a ConfigError naming the key") {
  Params p = defaults();
  p.set("count", std::int64_t{2147483648});
  try {
    (void)p.as<Sample>();
    FAIL("no error");
  } catch (const ConfigError& e) {
    CHECK(e.key() == "count");
    CHECK(std::string(e.what()).find("out of range") != std::string::npos);
  }
  p = defaults();
  p.set("points", Ints{0, 4294967296});
  CHECK_THROWS_AS((void)p.as<Sample>(), ConfigError);
}

TEST_CASE("a per-coordinate value expands to m entries and refuses other counts") {
  PerCoordinate one{{2.0}};
  CHECK(one.expand(3) == Vector::Constant(3, 2.0));
  PerCoordinate two{{1.0, 2.0}};
  CHECK(two.expand(2)(1) == 2.0);
  CHECK_THROWS_AS(two.expand(3, "limit"), ConfigError);
  struct Limit {
    PerCoordinate limit;
  };
  SettingsSpec<Limit> limits;
  const ParamSpec& spec = limits.field("limit", &Limit::limit);
  CHECK(spec.per_coordinate());
  CHECK(spec.check(Value(Doubles{})).find("got none") != std::string::npos);
  CHECK(spec.check(Value(Doubles{1.0})).empty());
}

namespace {

// Defaults written once, as member initialisers (the host's tables do this).
struct Initialised {
  double period = 0.004;
  std::uint64_t seed = 1;
  int cpu = -1;
  long slack = 50;
  bool on = true;
  std::string name = "task";
  std::vector<double> tolerance{1.0};
  PerCoordinate limit{{20.0}};
  std::vector<int> points{0, 2};
  Strings paths;
  Rows eye{{1, 0}, {0, 1}};

  static const SettingsSpec<Initialised>& spec() {
    using S = Initialised;
    static const auto s = [] {
      SettingsSpec<S> s;
      s.defaulted("period", &S::period).above(0).doc("a");
      s.defaulted("seed", &S::seed).at_least(0).doc("b");
      s.defaulted("cpu", &S::cpu).range(-1, 1023).doc("c");
      s.defaulted("slack", &S::slack).at_least(0).doc("d");
      s.defaulted("on", &S::on).doc("e");
      s.defaulted("name", &S::name).doc("f");
      s.defaulted("tolerance", &S::tolerance).per_coordinate().above(0).doc("g");
      s.defaulted("limit", &S::limit).above(0).doc("h");
      s.defaulted("points", &S::points).at_least(0).doc("i");
      s.defaulted("paths", &S::paths).doc("j");
      s.defaulted("eye", &S::eye).doc("k");
      return s;
    }();
    return s;
  }
};

}  // namespace

TEST_CASE("defaulted() declares the member's initialiser as the default, as the Value its type holds") {
  const auto& specs = Initialised::spec().params();
  REQUIRE(specs.size() == 11);
  for (const auto& spec : specs) CHECK(spec.presence() == ParamSpec::Presence::Defaulted);
  CHECK(*specs[0].default_value() == Value(0.004));
  CHECK(*specs[1].default_value() == Value(std::int64_t{1}));
  CHECK(*specs[2].default_value() == Value(std::int64_t{-1}));
  CHECK(*specs[3].default_value() == Value(std::int64_t{50}));
  CHECK(*specs[4].default_value() == Value(true));
  CHECK(*specs[5].default_value() == Value(std::string("task")));
  CHECK(*specs[6].default_value() == Value(Doubles{1.0}));
  CHECK(*specs[7].default_value() == Value(Doubles{20.0}));
  CHECK(specs[7].per_coordinate());
  CHECK(*specs[8].default_value() == Value(Ints{0, 2}));
  CHECK(*specs[9].default_value() == Value(Strings{}));
  CHECK(*specs[10].default_value() == Value(Rows{{1, 0}, {0, 1}}));
  // Every default is one the declaration accepts, and reads back as the initialiser.
  Params p;
  for (const auto& spec : specs) {
    CHECK(spec.check(*spec.default_value()).empty());
    p.set(spec.name(), *spec.default_value());
  }
  const auto s = p.as<Initialised>();
  const Initialised initial;
  CHECK(s.period == initial.period);
  CHECK(s.seed == initial.seed);
  CHECK(s.cpu == initial.cpu);
  CHECK(s.slack == initial.slack);
  CHECK(s.name == initial.name);
  CHECK(s.points == initial.points);
  CHECK(s.limit.values == initial.limit.values);
  CHECK(s.eye == initial.eye);
}

TEST_CASE("the settings reader names the key it cannot read") {
  Params p;
  CHECK_THROWS_WITH_AS((void)p.as<Initialised>(), "parameter 'period' has no value", ConfigError);
  for (const auto& spec : Initialised::spec().params()) p.set(spec.name(), *spec.default_value());
  p.set("name", 3.0);
  CHECK_THROWS_WITH_AS((void)p.as<Initialised>(), "parameter 'name' is read with the wrong type", ConfigError);
  // Integers are numbers, and a single number is an array of one.
  p.set("name", std::string("x"));
  p.set("period", std::int64_t{2});
  p.set("tolerance", 0.5);
  const auto s = p.as<Initialised>();
  CHECK(s.period == 2.0);
  CHECK(s.tolerance == Doubles{0.5});
}
