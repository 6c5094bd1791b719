// Settings validated as a whole, over every declaration there is (the host's
// tables and every registered component): a per-coordinate key has 1 or m
// entries, an empty array never lifts a limit, and a table never stands in
// for a value. Each bad value is refused at its own file:line:col.
#include "config/component_tables.hpp"
#include "config/document.hpp"
#include "config/host_tables.hpp"
#include "run/pipeline.hpp"
#include "test_support.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <sstream>

using namespace softservo;
using namespace softservo::host;

namespace {

// The tables of a small pipeline (m = 2), by name; `plugin` empty for host tables.
struct Table {
  std::string header;  // "[task]", "[[features]]"
  std::string plugin;
  std::vector<std::string> lines;
};

std::vector<Table> base_tables() {
  return {
      {"[task]", "", {"name = \"t\""}},
      {"[tracker]", "linear", {}},
      {"[[features]]", "point", {"points = [0]", "target = [340.0, 250.0]"}},
      {"[estimator]", "broyden", {}},
      {"[controller]", "robust_passivity", {}},
      {"[[robots]]", "mock", {"dof = 2"}},
      {"[safety]", "", {}},
  };
}

// A value of spec's type its declaration accepts, for required keys.
std::string sample(const ParamSpec& spec) {
  switch (spec.type()) {
    case ParamType::Bool:
      return "true";
    case ParamType::Int:
      return "1";
    case ParamType::Double:
      return spec.check(Value(1.0)).empty() ? "1.0" : "0.001";
    case ParamType::String:
      return "\"" + (spec.allowed().empty() ? std::string("x") : spec.allowed().front()) + "\"";
    case ParamType::Doubles: {
      std::string v = "[";
      for (int i = 0; i < std::max(spec.size(), 1); ++i) v += i ? ", 1.0" : "1.0";
      return v + "]";
    }
    case ParamType::Ints:
      return "[0]";
    case ParamType::Strings:
      return "[\"x\"]";
    case ParamType::Matrix:
      return "[[1.0, 0.0], [0.0, 1.0]]";
  }
  return "1";
}

// The pipeline text with `line` added to the table `header` (using `plugin`
// there, plus a value for each of its required keys); *at is the line
// number the added line lands on.
std::string pipeline(const std::string& header, const std::string& plugin, const std::string& line,
                     const std::vector<ParamSpec>& specs, int* at) {
  auto tables = base_tables();
  if (std::none_of(tables.begin(), tables.end(), [&](const Table& t) { return t.header == header; }))
    tables.push_back({header, plugin, {}});
  std::ostringstream out;
  int n = 0;
  auto put = [&](const std::string& s) {
    out << s << "\n";
    ++n;
  };
  for (const auto& t : tables) {
    put(t.header);
    const bool target = t.header == header;
    if (!t.plugin.empty()) put("plugin = \"" + (target && !plugin.empty() ? plugin : t.plugin) + "\"");
    const std::string key = line.substr(0, line.find(' '));
    // Another plugin in a component table: the base plugin's keys go (the
    // host keys of [[features]] stay).
    const bool keep = !target || plugin.empty() || plugin == t.plugin || t.header == "[[features]]";
    for (const auto& l : t.lines)
      if (keep && (!target || l.substr(0, l.find(' ')) != key)) put(l);
    if (target) {
      for (const auto& s : specs)
        if (s.presence() == ParamSpec::Presence::Required && s.name() != key && s.name() != "points" &&
            s.name() != "target" && s.name().find('.') == std::string::npos)
          put(s.name() + " = " + sample(s));
      put(line);
      *at = n;
    }
    put("");
  }
  return out.str();
}

// The error resolving and building `text` gives, or "" when it is accepted.
std::string error_of(const Registry& registry, const std::string& text, int* line = nullptr) {
  try {
    auto cfg = ConfigDocument::parse(text, "pipe.toml").resolve(registry);
    Pipeline::build(cfg, registry);
  } catch (const LocatedError& e) {
    if (line) *line = e.where().line;
    return e.what();
  } catch (const std::exception& e) {
    return std::string("not located: ") + e.what();
  }
  return "";
}

// Where each declaration can be placed: host tables, and every registered
// component in the table of its kind.
struct Declared {
  std::string header, plugin;
  std::vector<ParamSpec> specs;
};

std::vector<Declared> every_declaration(const Registry& registry) {
  std::vector<Declared> out{{"[task]", "", task_params()},         {"[safety]", "", safety_params()},
                            {"[filter]", "", filter_params()},     {"[realtime]", "", realtime_params()},
                            {"[progress]", "", progress_params()}, {"[[faults]]", "", fault_params()},
                            {"[plugins]", "", plugins_params()},   {"[[features]]", "point", feature_host_params()}};
  for (const auto& c : registry.components())
    out.push_back({table_header(*find_kind(c.info.kind)), c.info.name, c.info.params});
  return out;
}

}  // namespace

TEST_CASE("every per-coordinate key, in every table and component, takes 1 or m entries and nothing else") {
  auto registry = testing::build_registry();
  int checked = 0;
  std::vector<std::string> seen;
  for (const auto& d : every_declaration(*registry))
    for (const auto& spec : d.specs) {
      if (!spec.per_coordinate()) continue;
      INFO(d.header << " (" << d.plugin << ") " << spec.name());
      seen.push_back(d.plugin + (d.plugin.empty() ? "" : ".") + spec.name());
      for (const std::string& bad : {std::string("[1.0, 1.0, 1.0]"), std::string("[]")}) {
        int at = 0, line = 0;
        const auto text = pipeline(d.header, d.plugin, spec.name() + " = " + bad, d.specs, &at);
        const auto err = error_of(*registry, text, &line);
        INFO(text);
        CHECK(line == at);
        CHECK(err.find("pipe.toml:" + std::to_string(at) + ":") == 0);
        CHECK(err.find(spec.name()) != std::string::npos);
        ++checked;
      }
      for (const std::string& good : {std::string("[1.0, 2.0]"), std::string("1.0")}) {
        int at = 0;
        const auto text = pipeline(d.header, d.plugin, spec.name() + " = " + good, d.specs, &at);
        const auto err = error_of(*registry, text);
        // 1 or m entries pass this check; whatever else stops the pipeline is not about the count.
        CHECK(err.find(spec.name() + " has") == std::string::npos);
        CHECK(err.find("got none") == std::string::npos);
      }
    }
  MESSAGE(checked << " bad per-coordinate values refused: " << [&] {
    std::string s;
    for (auto& n : seen) s += n + " ";
    return s;
  }());
  // The keys the issue names are among them (a declaration losing its
  // per_coordinate() would drop out of the loop silently otherwise).
  for (const char* must :
       {"max_velocity", "max_acceleration", "box_min", "box_max", "tolerance", "robust_passivity.limit",
        "passivity.damping", "ibvs.max_velocity", "hirai_wada.max_velocity", "broyden.v_slow", "broyden.test_step",
        "least_squares.identify_amplitude"})
    CHECK_MESSAGE(std::find(seen.begin(), seen.end(), std::string(must)) != seen.end(), must);
}

TEST_CASE("a table never stands in for a value: `key = {}` is refused at its location for every key") {
  auto registry = testing::build_registry();
  int checked = 0;
  for (const auto& d : every_declaration(*registry))
    for (const auto& spec : d.specs) {
      if (spec.is_alias()) continue;
      INFO(d.header << " (" << d.plugin << ") " << spec.name());
      int at = 0, line = 0;
      const auto text = pipeline(d.header, d.plugin, spec.name() + " = {}", d.specs, &at);
      const auto err = error_of(*registry, text, &line);
      CHECK(line == at);
      CHECK(err.find("must be of type") != std::string::npos);
      ++checked;
    }
  CHECK(checked > 100);
  MESSAGE(checked << " keys refuse {}");
}

TEST_CASE("an empty array is refused where a per-coordinate or sized array is declared") {
  auto registry = testing::build_registry();
  int checked = 0;
  for (const auto& d : every_declaration(*registry))
    for (const auto& spec : d.specs) {
      const bool sized = spec.size() > 0 && (spec.type() == ParamType::Doubles || spec.type() == ParamType::Ints ||
                                             spec.type() == ParamType::Strings || spec.type() == ParamType::Matrix);
      if (!(spec.per_coordinate() || spec.scalar_ok() || sized)) continue;
      INFO(d.header << " (" << d.plugin << ") " << spec.name());
      int at = 0, line = 0;
      const auto text = pipeline(d.header, d.plugin, spec.name() + " = []", d.specs, &at);
      const auto err = error_of(*registry, text, &line);
      CHECK(line == at);
      CHECK(err.find(spec.name()) != std::string::npos);
      ++checked;
    }
  CHECK(checked > 20);
}

TEST_CASE("an unknown sub-table is an unknown key even when empty") {
  auto registry = testing::build_registry();
  int at = 0, line = 0;
  const auto text = pipeline("[safety]", "", "max_velocityy = {}", {}, &at);
  const auto err = error_of(*registry, text, &line);
  CHECK(line == at);
  CHECK(err.find("unknown key 'max_velocityy'") != std::string::npos);
  CHECK(err.find("did you mean 'max_velocity'") != std::string::npos);
}

TEST_CASE("--set 'safety.max_velocity=[]' and '={}' are refused, never an unlimited run") {
  auto registry = testing::build_registry();
  int at = 0;
  const auto text = pipeline("[safety]", "", "max_velocity = 50.0", {}, &at);
  for (const char* v : {"[]", "{}"}) {
    std::string err;
    try {
      auto cfg = ConfigDocument::parse(text, "pipe.toml", {std::string("safety.max_velocity=") + v}).resolve(*registry);
      Pipeline::build(cfg, *registry);
    } catch (const LocatedError& e) {
      err = e.what();
    }
    INFO(v);
    CHECK(err.find("--set safety.max_velocity=") == 0);
    CHECK(err.find("max_velocity") != std::string::npos);
  }
}

TEST_CASE("a deprecated key name warns once with its location and means the new name") {
  auto registry = testing::build_registry();
  int at = 0;
  const auto text = pipeline("[tracker]", "linear", "points = [[300.0, 200.0]]", {}, &at);
  auto cfg = ConfigDocument::parse(text, "pipe.toml").resolve(*registry);
  REQUIRE(cfg.warnings.size() == 1);
  CHECK(cfg.warnings[0].find("warning: pipe.toml:" + std::to_string(at) + ":") == 0);
  CHECK(cfg.warnings[0].find("'points' is deprecated; it is now 'initial_points'") != std::string::npos);
  CHECK(cfg.tracker.params.values().at("initial_points") == Value(Rows{{300.0, 200.0}}));
  CHECK_FALSE(cfg.tracker.params.has("points"));
  CHECK(cfg.resolved_toml.find("initial_points") != std::string::npos);

  // Both names in the file: refused. The new name from --set: the override wins.
  const auto both = pipeline("[tracker]", "linear", "points = [[1.0, 2.0]]\ninitial_points = [[3.0, 4.0]]", {}, &at);
  CHECK(error_of(*registry, both).find("give only initial_points") != std::string::npos);
  auto over = ConfigDocument::parse(text, "pipe.toml", {"tracker.initial_points=[[5.0, 6.0]]"}).resolve(*registry);
  CHECK(over.tracker.params.values().at("initial_points") == Value(Rows{{5.0, 6.0}}));
}
