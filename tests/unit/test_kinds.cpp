// The kinds table (softservo/kinds.hpp) and its readers: every reader
// agrees with the rows, and every kind's pipeline table is checked the same
// way (its shape, its presence, its `plugin`, its keys), row by row.
#include "../text_file.hpp"
#include "config/component_tables.hpp"
#include "config/document.hpp"
#include "plugin/library_index.hpp"
#include "run/pipeline.hpp"
#include "scaffold/embedded_files.hpp"
#include "scaffold/templates.hpp"
#include "softservo/plugin.hpp"
#include "test_support.hpp"

#include <doctest/doctest.h>

#include <filesystem>
#include <set>
#include <sstream>
#include <string>
#include <vector>

using namespace softservo;
using namespace softservo::host;

namespace {

// The interface column reaches kind_of<T>() and KindTag.
struct SomeFeature : Feature {};
struct SomeObserver : Observer {};
static_assert(kind_of<SomeFeature>() == KindTag<Feature>::kind);
static_assert(kind_of<SomeObserver>() == KindTag<Observer>::kind && KindTag<Observer>::row.array);
static_assert(find_kind(static_cast<Kind>(kKindCount)) == nullptr);

const Registry& registry() {
  static const auto r = [] {
    auto reg = softservo::testing::build_registry();
    reg->add_library(std::string(SOFTSERVO_TEST_PLUGIN_DIR) + "/recording_observer_plugin.so");
    return reg;
  }();
  return *r;
}

// A pipeline with a table of every kind: the simulated vision task and a
// recording observer.
std::string every_kind() {
  static const std::string recording = (std::filesystem::temp_directory_path() / "kinds-test-observer.txt").string();
  return softservo::testing::read_text(softservo::testing::source_path("configs/sim_point_2dof_vision.toml")) +
         "\n[[observers]]\nplugin = \"test.recorder\"\npath = \"" + recording + "\"\n";
}

// The text with every top-level table named `table` left out (each table
// runs from its [header] line to the next one).
std::string without(const std::string& text, std::string_view table) {
  std::string out, line;
  bool skipping = false;
  std::istringstream in(text);
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] == '[') {
      const std::string name = line.substr(line.find_first_not_of('['), line.find(']') - line.find_first_not_of('['));
      skipping = name == table;
    }
    if (!skipping) out += line + "\n";
  }
  return out;
}

// The text with each `table`'s keys left out: its header alone.
std::string emptied(const std::string& text, const KindRow& row) {
  return without(text, row.table) + table_header(row) + "\n";
}

std::string error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    ConfigDocument::parse(text, "pipe.toml", overrides).resolve(registry());
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

// "camera" or "features[0]": the first table of the kind.
std::string first_table(const KindRow& row) { return std::string(row.table) + (row.array ? "[0]" : ""); }

}  // namespace

TEST_CASE("every row has its own name and table, and the SDK's lookups reach it") {
  std::set<std::string> names, tables;
  for (const KindRow& row : kKinds) {
    INFO(row.name);
    CHECK(names.insert(std::string(row.name)).second);
    CHECK(tables.insert(std::string(row.table)).second);
    CHECK(std::string(to_string(row.kind)) == row.name);
    CHECK(find_kind(row.kind) == &row);
    CHECK(find_kind(row.name) == &row);
    // The registry's cached index spells kinds by name.
    CHECK(kind_named(std::string(row.name)) == row.kind);
  }
  CHECK(std::string(to_string(static_cast<Kind>(kKindCount))) == "?");
  CHECK_FALSE(kind_named("features").has_value());  // a table, not a kind
  int visited = 0;
  for_each_kind([&](auto tag) {
    CHECK(&tag.row == &kKinds[static_cast<std::size_t>(visited)]);
    ++visited;
  });
  CHECK(visited == static_cast<int>(kKindCount));
}

TEST_CASE("the host declares exactly the keys each row says it reads in the kind's table") {
  for (const KindRow& row : kKinds) {
    INFO(row.name);
    std::vector<std::string> declared, said;
    for (const auto& spec : host_keys(row.kind)) declared.push_back(spec.name());
    for (std::string_view key : row.host_keys) said.emplace_back(key);
    CHECK(declared == said);
  }
}

TEST_CASE("new-plugin has a skeleton of exactly the kinds whose row says so, and nothing else is embedded") {
  std::vector<std::string> expected;
  for (const KindRow& row : kKinds) {
    INFO(row.name);
    const auto files = scaffold::files(row.name);
    CHECK(files.empty() == !row.scaffold);
    if (row.scaffold) expected.emplace_back(row.name);
    std::set<std::string> paths;
    for (const auto& f : files) {
      paths.insert(f.path);
      // Every placeholder is one new-plugin replaces.
      const std::string text = scaffold::substitute(f.text, "my_thing", "MyThing", std::string(row.name));
      CHECK(text.find('@') == std::string::npos);
    }
    if (row.scaffold) CHECK(paths == std::set<std::string>{"CMakeLists.txt", "README.md", "@NAME@.cpp"});
  }
  CHECK(scaffold::kinds() == expected);
  // Every embedded file belongs to the common part or to a kind with a skeleton.
  for (std::size_t i = 0; i < scaffold::kEmbeddedFileCount; ++i) {
    const std::string path = scaffold::kEmbeddedFiles[i].path;
    const std::string folder = path.substr(0, path.find('/'));
    INFO(path);
    const KindRow* row = find_kind(folder);
    CHECK((folder == "common" || (row && row->scaffold)));
  }
}

TEST_CASE("every kind's table: left out, of the wrong shape, emptied, naming another kind, with an unknown key") {
  REQUIRE(error_of(every_kind()) == "");
  for (const KindRow& row : kKinds) {
    INFO(row.name);
    const std::string table(row.table);
    // Left out: required tables are missing at the file's first line;
    // optional ones are simply not there.
    const std::string absent = error_of(without(every_kind(), table));
    CHECK(absent == (row.required ? "pipe.toml:1:1: missing table " + table_header(row) : ""));
    // A value where the table belongs.
    CHECK(error_of(every_kind(), {table + "=3"}) ==
          "--set " + table + "=3:1:5: '" + table + "' must be " +
              (row.array ? "an array of tables: write [[" + table + "]]" : "a table: write [" + table + "]"));
    // No element at all, for an array: refused if the kind is required,
    // else a pipeline without one (`--set observers=[]` drops the file's).
    if (row.array) {
      CHECK(error_of(table + " = []\n" + without(every_kind(), table)) ==
            (row.required ? "pipe.toml:1:" + std::to_string(table.size() + 4) + ": " + table_header(row) + " is empty"
                          : ""));
      CHECK(error_of(every_kind(), {table + "=[]"}) ==
            (row.required ? "--set " + table + "=[]:1:5: " + table_header(row) + " is empty" : ""));
    }
    // A table without `plugin`.
    const std::string no_plugin = error_of(emptied(every_kind(), row));
    CHECK(no_plugin.find("[" + first_table(row) + "] needs a 'plugin' key naming " +
                         (std::string("aeiou").find(row.name[0]) != std::string::npos ? "an " : "a ") +
                         std::string(row.name)) != std::string::npos);
    // A component of another kind.
    const RegisteredComponent* other = nullptr;
    for (const auto& c : registry().components())
      if (c.info.kind != row.kind && !other) other = &c;
    REQUIRE(other);
    const std::string wrong = error_of(every_kind(), {first_table(row) + ".plugin=" + other->info.name});
    CHECK(wrong.find("'" + other->info.name + "' is " +
                     (std::string("aeiou").find(to_string(other->info.kind)[0]) != std::string::npos ? "an " : "a ") +
                     to_string(other->info.kind) + ", not ") != std::string::npos);
    // A key the component does not declare.
    const std::string unknown = error_of(every_kind(), {first_table(row) + ".no_such_key=1"});
    CHECK(unknown.find("unknown key 'no_such_key' in [" + first_table(row) + "] (") != std::string::npos);
  }
}

TEST_CASE("a pipeline's components come in the table's order, each of its row's interface, named by its table") {
  const PipelineConfig cfg = ConfigDocument::parse(every_kind(), "pipe.toml").resolve(registry());
  const Pipeline p = Pipeline::build(cfg, registry());
  const auto components = p.components();
  REQUIRE(components.size() == kKindCount);  // one table of each kind in every_kind()
  for (std::size_t i = 0; i < components.size(); ++i) {
    const KindRow& row = kKinds[i];
    INFO(row.name);
    CHECK(components[i].table == first_table(row));
    CHECK(visit_kind(row.kind, [&](auto tag) {
      return dynamic_cast<const typename decltype(tag)::Interface*>(components[i].component) != nullptr;
    }));
  }
}

TEST_CASE("a component of a kind no row has is skipped with its reason; its library's other components load") {
  Registry r;
  r.add_library(std::string(SOFTSERVO_TEST_PLUGIN_DIR) + "/unknown_kind_plugin.so");
  CHECK(r.find("test_known_kind") != nullptr);
  CHECK(r.find("test_unknown_kind") == nullptr);
  bool said = false;
  for (const auto& f : r.failures())
    said = said || f.reason.find("component 'test_unknown_kind' is of kind 99, which this host does not know") !=
                       std::string::npos;
  CHECK(said);
  for (const auto& c : r.components()) CHECK(find_kind(c.info.kind) != nullptr);
}
