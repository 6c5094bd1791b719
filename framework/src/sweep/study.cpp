#include "sweep/study.hpp"

#include "config/key_depth.hpp"
#include "sweep/fnv_hash.hpp"
#include "sweep/toml_text.hpp"
#include "util/checked_file.hpp"
#include "util/suggest.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <unordered_map>

namespace softservo::host {

namespace {

SourceLoc loc_of(const toml::source_region& src, const std::string& file) {
  return SourceLoc{file, static_cast<int>(src.begin.line), static_cast<int>(src.begin.column)};
}
SourceLoc loc_of(const toml::node& n, const std::string& file) { return loc_of(n.source(), file); }

// Rejects keys of `table` not in `allowed`, at the key, with a suggestion.
void check_keys(const toml::table& table, const std::vector<std::string>& allowed, const std::string& what,
                const std::string& file) {
  for (auto&& [k, v] : table) {
    const std::string key(k.str());
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
      throw LocatedError(loc_of(k.source(), file), "unknown key '" + key + "' in " + what + did_you_mean(key, allowed));
  }
}

// Entries of a table in the order they are written (toml++ keeps keys sorted).
std::vector<std::pair<std::string, const toml::node*>> in_file_order(const toml::table& t) {
  std::vector<std::pair<std::string, const toml::node*>> out;
  for (auto&& [k, v] : t) out.emplace_back(std::string(k.str()), &v);
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    const auto &x = a.second->source().begin, &y = b.second->source().begin;
    return x.line != y.line ? x.line < y.line : x.column < y.column;
  });
  return out;
}

// KEY = VALUE overrides of a table: nested (non-inline) tables are dotted
// keys (`world.camera.roll_deg = 30` is "world.camera.roll_deg"); an inline
// table is a value that replaces the whole table it names.
void flatten(const toml::table& t, const std::string& prefix, const std::string& file,
             std::vector<std::pair<std::string, const toml::node*>>& out) {
  for (auto& [k, v] : in_file_order(t)) {
    const std::string key = prefix.empty() ? k : prefix + "." + k;
    if (auto* sub = v->as_table(); sub && !sub->is_inline())
      flatten(*sub, key, file, out);
    else
      out.emplace_back(key, v);
  }
}

const toml::table& as_table(const toml::node& n, const std::string& what, const std::string& file) {
  const auto* t = n.as_table();
  if (!t) throw LocatedError(loc_of(n, file), what + " must be a table of KEY = VALUE overrides");
  return *t;
}

std::vector<StudyOverride> overrides_of(const toml::node& n, const std::string& what, const std::string& file) {
  std::vector<std::pair<std::string, const toml::node*>> flat;
  flatten(as_table(n, what, file), "", file, flat);
  std::vector<StudyOverride> out;
  out.reserve(flat.size());
  for (auto& [k, v] : flat) out.push_back({k, toml_text(*v), loc_of(*v, file)});
  return out;
}

std::string string_key(const toml::table& t, const char* key, const std::string& what, const std::string& file,
                       bool required, const SourceLoc& table_where) {
  const toml::node* n = t.get(key);
  if (!n) {
    if (required) throw LocatedError(table_where, what + ": missing required key '" + key + "'");
    return {};
  }
  auto s = n->value<std::string>();
  if (!s) throw LocatedError(loc_of(*n, file), what + " " + key + " must be a string");
  return *s;
}

std::vector<std::int64_t> read_seeds(const toml::node& v, const std::string& what, const std::string& file) {
  const auto* arr = v.as_array();
  if (!arr || arr->empty()) throw LocatedError(loc_of(v, file), what + " seeds must be a non-empty list of integers");
  std::vector<std::int64_t> out;
  std::set<std::int64_t> seen;
  for (const auto& e : *arr) {
    auto x = e.value<std::int64_t>();
    if (!e.is_integer() || !x || *x < 0)
      throw LocatedError(loc_of(e, file), what + " seeds: each seed must be a non-negative integer");
    if (!seen.insert(*x).second)
      throw LocatedError(loc_of(e, file), what + " seeds: " + std::to_string(*x) + " appears twice");
    out.push_back(*x);
  }
  return out;
}

double read_timeout(const toml::node& v, const std::string& what, const std::string& file) {
  auto x = v.value<double>();
  if (!x || !(*x > 0) || !std::isfinite(*x))
    throw LocatedError(loc_of(v, file), what + " timeout_s must be a positive number of seconds");
  return *x;
}

StudyGroup read_group(const toml::table& t, std::size_t i, const std::string& file) {
  StudyGroup g;
  g.where = loc_of(t, file);
  const std::string what = "[[groups]] #" + std::to_string(i + 1);
  check_keys(t, {"name", "pipeline", "seeds", "timeout_s", "set", "oracle", "axes", "cases"}, what, file);
  if (auto* v = t.get("seeds")) g.seeds = read_seeds(*v, what, file);
  if (auto* v = t.get("timeout_s")) g.timeout_s = read_timeout(*v, what, file);
  g.name = string_key(t, "name", what, file, false, g.where);
  if (g.name.empty()) g.name = "g" + std::to_string(i + 1);
  for (char c : g.name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'))
      throw LocatedError(
          t.get("name") ? loc_of(*t.get("name"), file) : g.where,
          what + " name '" + g.name + "': use letters, digits, '-', '_' and '.' only (it names directories)");
  g.pipeline = string_key(t, "pipeline", what, file, true, g.where);
  const std::filesystem::path p(g.pipeline);
  g.pipeline_path = (p.is_absolute() ? p : std::filesystem::path(file).parent_path() / p).lexically_normal().string();
  // The non-throwing overload: a path the system refuses (too long, a
  // component that is not a directory) is this key's error, not an escape.
  std::error_code ec;
  if (!std::filesystem::is_regular_file(g.pipeline_path, ec))
    throw LocatedError(loc_of(*t.get("pipeline"), file),
                       what + " pipeline '" + g.pipeline +
                           "': " + (ec && ec != std::errc::no_such_file_or_directory ? ec.message() : "no such file") +
                           " (" + g.pipeline_path + ")");
  if (auto* n = t.get("set")) g.set = overrides_of(*n, what + " set", file);
  if (auto* n = t.get("oracle")) {
    g.oracle = overrides_of(*n, what + " oracle", file);
    if (g.oracle.empty()) throw LocatedError(loc_of(*n, file), what + " oracle is empty: name the twin's estimator");
  }
  if (auto* n = t.get("axes")) {
    std::vector<std::pair<std::string, const toml::node*>> flat;
    flatten(as_table(*n, what + " axes", file), "", file, flat);
    for (auto& [k, v] : flat) {
      const auto* values = v->as_array();
      if (!values || values->empty())
        throw LocatedError(loc_of(*v, file), what + " axis '" + k + "' must be a non-empty list of values");
      StudyGroup::Axis axis{k, {}};
      for (const auto& value : *values) axis.values.push_back({k, toml_text(value), loc_of(value, file)});
      g.axes.push_back(std::move(axis));
    }
  }
  if (auto* n = t.get("cases")) {
    const auto* arr = n->as_array();
    if (!arr || !arr->is_array_of_tables())
      throw LocatedError(loc_of(*n, file), what + " cases must be an array of tables: write [[groups.cases]]");
    for (const auto& c : *arr) {
      auto o = overrides_of(c, what + " case", file);
      if (o.empty()) throw LocatedError(loc_of(c, file), what + ": an explicit case needs at least one KEY = VALUE");
      g.cases.push_back(std::move(o));
      g.case_where.push_back(loc_of(c, file));
    }
  }
  return g;
}

// The grid of a group: every combination of its axes' values, the first
// axis varying slowest.
std::vector<std::vector<StudyOverride>> grid_of(const StudyGroup& g) {
  std::vector<std::vector<StudyOverride>> out;
  if (g.axes.empty()) return out;
  std::vector<std::size_t> at(g.axes.size(), 0);
  while (true) {
    std::vector<StudyOverride> c;
    for (std::size_t a = 0; a < g.axes.size(); ++a) c.push_back(g.axes[a].values[at[a]]);
    out.push_back(std::move(c));
    std::size_t a = g.axes.size();
    while (a > 0 && ++at[a - 1] == g.axes[a - 1].values.size()) at[--a] = 0;
    if (a == 0) return out;
  }
}

// How many cases a group asks for, and how many varied values they hold,
// without making them: its grid (the product of its axes' lengths, each
// case one value an axis) and its explicit cases, each once per seed.
// Saturates at kSaturated, so no product overflows (and a count below it is
// exact, for the message).
constexpr std::uint64_t kSaturated = std::uint64_t{1} << 62;

std::uint64_t saturating_product(std::uint64_t a, std::uint64_t b) {
  return a == 0 || b <= kSaturated / a ? std::min(kSaturated, a * b) : kSaturated;
}

struct GroupSize {
  std::uint64_t cases = 0, values = 0;
};

GroupSize size_of(const StudyGroup& g, std::size_t study_seeds) {
  std::uint64_t grid = g.axes.empty() ? 0 : 1;
  for (const auto& a : g.axes) grid = saturating_product(grid, a.values.size());
  std::uint64_t variants = std::min(kSaturated, grid + g.cases.size());
  std::uint64_t values = saturating_product(grid, g.axes.size());
  for (const auto& c : g.cases) values = std::min(kSaturated, values + c.size());
  if (variants == 0) variants = 1;
  const std::uint64_t seeds = std::max<std::uint64_t>(1, g.seeds.empty() ? study_seeds : g.seeds.size());
  return {saturating_product(variants, seeds), saturating_product(values, seeds)};
}

// Before anything is expanded: a 1 KB file can ask for 10^7 cases. Returns
// the number of cases.
std::uint64_t check_study_size(const Study& s) {
  GroupSize total;
  for (const auto& g : s.groups) {
    const GroupSize n = size_of(g, s.seeds.size());
    total.cases = std::min(kSaturated, total.cases + n.cases);
    total.values = std::min(kSaturated, total.values + n.values);
    const auto over = [&](std::uint64_t limit, std::uint64_t alone, const char* what) {
      throw LocatedError(g.where, "the study asks for more than " + std::to_string(limit) + " " + what + " (group '" +
                                      g.name + "' alone for " + (alone >= kSaturated ? "more" : std::to_string(alone)) +
                                      "): split it into several studies, or vary fewer values at once");
    };
    if (total.cases > kMaxStudyCases) over(kMaxStudyCases, n.cases, "cases");
    if (total.values > kMaxStudyValues) over(kMaxStudyValues, n.values, "varied values");
  }
  return total.cases;
}

// What makes a case itself: its varied values and its seed.
std::string identity_of(const StudyCase& c) {
  std::string identity;
  for (const auto& o : c.varied) identity += o.text() + "\n";
  if (c.seed) identity += "seed=" + std::to_string(*c.seed) + "\n";
  return identity;
}

// A case's id: its group and 16 hex digits of a hash of its values and seed.
// Two distinct cases whose hashes collide (about once in 10^10 studies of
// 10^5 cases) are told apart by a suffix; the same values and seed twice is
// an error. `case_of` maps each id given so far to its case's index.
std::string unique_id(const Study& s, const StudyCase& c, std::unordered_map<std::string, std::size_t>& case_of) {
  const StudyGroup& g = s.groups[c.group];
  const std::string identity = identity_of(c);
  const std::string base = g.name + "-" + hex64(stable_hash(identity));
  std::string id = base;
  for (int k = 2;; ++k) {
    auto [it, fresh] = case_of.try_emplace(id, s.cases.size());
    if (fresh) return id;
    if (identity_of(s.cases[it->second]) == identity)
      throw LocatedError(c.where,
                         "case " + id + " of group '" + g.name + "' is listed twice (the same values and seed)");
    id = base + "-" + std::to_string(k);
  }
}

// The variants of a group: the grid then the explicit cases (a group with
// neither is one case: its pipeline with its `set`), with where each is written.
std::vector<std::pair<std::vector<StudyOverride>, SourceLoc>> variants_of(const StudyGroup& g) {
  std::vector<std::pair<std::vector<StudyOverride>, SourceLoc>> out;
  for (auto& v : grid_of(g)) {
    const SourceLoc where = v.front().where;
    out.emplace_back(std::move(v), where);
  }
  for (std::size_t c = 0; c < g.cases.size(); ++c) out.emplace_back(g.cases[c], g.case_where[c]);
  if (out.empty()) out.emplace_back(std::vector<StudyOverride>{}, g.where);
  return out;
}

// Per group, every variant once per seed.
void expand_cases(Study& s, std::uint64_t count) {
  s.cases.reserve(count);
  std::unordered_map<std::string, std::size_t> case_of;
  case_of.reserve(count);
  for (std::size_t gi = 0; gi < s.groups.size(); ++gi) {
    const auto& g = s.groups[gi];
    std::vector<std::optional<std::int64_t>> seeds;
    for (auto x : g.seeds.empty() ? s.seeds : g.seeds) seeds.emplace_back(x);
    if (seeds.empty()) seeds.emplace_back();
    for (auto& variant : variants_of(g))
      for (std::size_t k = 0; k < seeds.size(); ++k) {
        StudyCase c;
        c.index = static_cast<int>(s.cases.size());
        c.group = gi;
        // The last seed takes the variant's values; the others copy them.
        c.varied = k + 1 == seeds.size() ? std::move(variant.first) : variant.first;
        c.seed = seeds[k];
        c.where = variant.second;
        c.id = unique_id(s, c, case_of);
        for (const auto& o : c.varied)
          if (std::find(s.columns.begin(), s.columns.end(), o.key) == s.columns.end()) s.columns.push_back(o.key);
        s.cases.push_back(std::move(c));
      }
  }
}

}  // namespace

bool in_shard(int index, int shard, int shards) { return index % shards == shard - 1; }

Study load_study(const std::string& path) {
  const ReadResult file = try_read_regular_file(path, kMaxPipelineFileBytes, "a study file");
  if (!file.reason.empty()) throw LocatedError(SourceLoc{path, 0, 0}, "cannot read the study file: " + file.reason);
  return parse_study(file.text, path);
}

Study parse_study(const std::string& text, const std::string& path) {
  Study s;
  s.path = path;
  // The pipeline file's nesting cap: toml++ recurses once per level.
  check_key_depth(text, path);
  toml::table root;
  try {
    root = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    const auto& b = e.source().begin;
    throw LocatedError(SourceLoc{path, static_cast<int>(b.line), static_cast<int>(b.column)},
                       "syntax error: " + std::string(e.description()));
  }
  check_keys(root, {"study", "groups"}, "the study file (tables: [study], [[groups]])", path);
  s.name = std::filesystem::path(path).stem().string();
  if (auto* n = root.get("study")) {
    const auto& t = as_table(*n, "[study]", path);
    check_keys(t, {"name", "timeout_s", "seeds"}, "[study]", path);
    if (auto name = string_key(t, "name", "[study]", path, false, loc_of(t, path)); !name.empty()) s.name = name;
    if (auto* v = t.get("timeout_s")) s.timeout_s = read_timeout(*v, "[study]", path);
    if (auto* v = t.get("seeds")) s.seeds = read_seeds(*v, "[study]", path);
  }
  const toml::node* groups = root.get("groups");
  if (!groups) throw LocatedError(SourceLoc{path, 0, 0}, "no [[groups]]: a study needs at least one base pipeline");
  const auto* arr = groups->as_array();
  if (!arr || !arr->is_array_of_tables() || arr->empty())
    throw LocatedError(loc_of(*groups, path), "'groups' must be an array of tables: write [[groups]]");
  std::set<std::string> names;
  for (std::size_t i = 0; i < arr->size(); ++i) {
    s.groups.push_back(read_group(*arr->get(i)->as_table(), i, path));
    if (!names.insert(s.groups.back().name).second)
      throw LocatedError(s.groups.back().where, "group name '" + s.groups.back().name + "' is used twice");
  }

  expand_cases(s, check_study_size(s));
  return s;
}

std::vector<StudyOverride> case_overrides(const Study& s, const StudyCase& c) {
  const StudyGroup& g = s.groups[c.group];
  std::vector<StudyOverride> out = g.set;
  out.insert(out.end(), c.varied.begin(), c.varied.end());
  if (c.seed) out.push_back({"task.seed", std::to_string(*c.seed), c.where});
  return out;
}

std::vector<StudyOverride> twin_overrides(const Study& s, const StudyCase& c) {
  const StudyGroup& g = s.groups[c.group];
  if (g.oracle.empty()) return {};
  std::vector<StudyOverride> out = case_overrides(s, c);
  out.insert(out.end(), g.oracle.begin(), g.oracle.end());
  return out;
}

}  // namespace softservo::host
