#include "kit.hpp"

#include "isolate.hpp"

#include "softservo/conformance/allocation_counter.hpp"
#include "synthetic_images.hpp"

#include <Eigen/QR>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <system_error>

namespace softservo::conformance::detail {

bool has_trait(const ComponentInfo& info, const std::string& trait) {
  return std::find(info.traits.begin(), info.traits.end(), trait) != info.traits.end();
}

const ParamSpec* find_param(const ComponentInfo& info, const std::string& name) {
  for (const auto& p : info.params)
    if (p.name() == name) return &p;
  return nullptr;
}

namespace {

// A number the spec's bounds accept, preferring 1.
double in_range_number(const ParamSpec& spec, bool integer) {
  for (double candidate : {1.0, 0.0, 2.0, 10.0, -1.0, 100.0, 0.5, 0.01, 1e3, 1e6, -1e3})
    if ((!integer || candidate == std::floor(candidate)) &&
        spec.check(integer ? Value(std::int64_t(candidate)) : Value(candidate)).empty())
      return candidate;
  return 1.0;
}

int array_size(const ParamSpec& spec, int m) { return spec.size() >= 0 ? spec.size() : std::max(1, m); }

}  // namespace

Value sample_value(const ParamSpec& spec, int m) {
  if (spec.default_value()) return *spec.default_value();
  const int n = array_size(spec, m);
  switch (spec.type()) {
    case ParamType::Bool:
      return false;
    case ParamType::Int:
      return std::int64_t(in_range_number(spec, true));
    case ParamType::Double:
      return in_range_number(spec, false);
    case ParamType::String:
      return spec.allowed().empty() ? std::string() : spec.allowed().front();
    case ParamType::Doubles:
      return Doubles(static_cast<std::size_t>(n), in_range_number(spec, false));
    case ParamType::Ints:
      return Ints(static_cast<std::size_t>(n), std::int64_t(in_range_number(spec, true)));
    case ParamType::Strings:
      return Strings(1, spec.allowed().empty() ? std::string("x") : spec.allowed().front());
    case ParamType::Matrix: {
      const int rows = spec.size() >= 0 ? spec.size() : std::max(1, m);
      const int cols = std::max(1, m);
      Rows r(static_cast<std::size_t>(rows), std::vector<double>(static_cast<std::size_t>(cols), 0.0));
      for (int i = 0; i < std::min(rows, cols); ++i) r[i][i] = 1.0;
      return r;
    }
  }
  return false;
}

std::pair<Value, std::string> bad_value(const ParamSpec& spec) {
  const bool numeric = spec.type() == ParamType::Int || spec.type() == ParamType::Double ||
                       spec.type() == ParamType::Doubles || spec.type() == ParamType::Ints ||
                       spec.type() == ParamType::Matrix;
  if (numeric && spec.has_bounds()) {
    // Walk outward from the accepted sample until the spec refuses.
    for (double x : {-1.0, -1e-9, 0.0, -1e3, 1e9, 1e300, -1e300, 1.5, 256.0, 1e5, 2.0})
      for (const Value& v :
           {Value(x), Value(std::int64_t(std::llround(std::clamp(x, -1e15, 1e15)))),
            Value(Doubles(static_cast<std::size_t>(std::max(1, spec.size())), x)),
            Value(Ints(static_cast<std::size_t>(std::max(1, spec.size())), std::llround(std::clamp(x, -1e15, 1e15)))),
            Value(Rows(1, std::vector<double>(1, x)))}) {
        if (v.index() != sample_value(spec, 1).index()) continue;
        if (!spec.check(v).empty()) return {v, "out of range " + spec.describe_range()};
      }
  }
  if (spec.type() == ParamType::String && !spec.allowed().empty())
    return {std::string("no-such-choice"), "not in the set"};
  if (spec.type() == ParamType::Strings && !spec.allowed().empty())
    return {Strings{"no-such-choice"}, "not in the set"};
  if (spec.size() >= 0 && (spec.type() == ParamType::Doubles || spec.type() == ParamType::Ints) && !spec.scalar_ok())
    return {spec.type() == ParamType::Doubles ? Value(Doubles(static_cast<std::size_t>(spec.size() + 1), 0.0))
                                              : Value(Ints(static_cast<std::size_t>(spec.size() + 1), 0)),
            "wrong size"};
  // Nothing narrower to violate: a value of the wrong type.
  if (spec.type() == ParamType::String || spec.type() == ParamType::Strings) return {true, "wrong type"};
  return {std::string("not-a-" + std::string(softservo::to_string(spec.type()))), "wrong type"};
}

Params default_params(const ComponentInfo& info, int m, std::vector<std::string>* synthesized) {
  Params p;
  for (const auto& spec : info.params) {
    if (spec.presence() == ParamSpec::Presence::Optional) continue;
    if (spec.presence() == ParamSpec::Presence::Required) {
      if (synthesized) synthesized->push_back(spec.name());
      // A camera's required source gets a folder of synthetic frames, the one
      // kind of source every file-based camera can be expected to read.
      if (info.kind == Kind::Camera && spec.type() == ParamType::String &&
          (spec.name() == "path" || spec.name() == "file" || spec.name() == "source")) {
        p.set(spec.name(), synthetic_frame_folder());
        continue;
      }
    }
    p.set(spec.name(), sample_value(spec, m));
  }
  // A tracker's starting points, when it takes them: the dots of the
  // synthetic scene the tracker checks render. A tracker that reads x
  // (its points are a mapping of the robots' coordinates) keeps its own.
  // (An outline tracker's points are not dots: its own count and start.)
  if (info.kind == Kind::Tracker && !has_trait(info, "reads-x") && !has_trait(info, "outline")) {
    // `initial_points` is the name in-tree trackers use; `initial` the one
    // older third-party trackers may still declare.
    for (const char* key : {"initial_points", "initial"})
      if (const ParamSpec* s = find_param(info, key); s && !s->is_alias() && s->type() == ParamType::Matrix) {
        Rows rows;
        for (const auto& d : tracker_dots()) rows.push_back({d.x, d.y});
        p.set(key, rows);
        break;
      }
    if (const ParamSpec* s = find_param(info, "count"); s && s->type() == ParamType::Int)
      p.set("count", std::int64_t(tracker_dots().size()));
  }
  return p;
}

Params configured_params(const ComponentInfo& info, int m, const Options& opt, std::vector<std::string>* synthesized) {
  Params p = default_params(info, m, synthesized);
  for (const auto& [key, value] : opt.overrides)
    if (find_param(info, key)) p.set(key, value);
  return p;
}

namespace {

// A declaration's numeric bounds, read back from its describe_range() text
// ("[0, 1]", "(0, 1]", ">= 0", "> 0", "<= 5", "< 5"); ±inf where absent.
struct Bounds {
  double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
  bool lo_inclusive = true, hi_inclusive = true;
};

Bounds bounds_of(const ParamSpec& spec) {
  Bounds b;
  if (!spec.has_bounds() || !spec.allowed().empty()) return b;
  const std::string t = spec.describe_range();
  try {
    if (t.rfind(">= ", 0) == 0)
      b.lo = std::stod(t.substr(3));
    else if (t.rfind("> ", 0) == 0)
      b.lo = std::stod(t.substr(2)), b.lo_inclusive = false;
    else if (t.rfind("<= ", 0) == 0)
      b.hi = std::stod(t.substr(3));
    else if (t.rfind("< ", 0) == 0)
      b.hi = std::stod(t.substr(2)), b.hi_inclusive = false;
    else if (t.size() > 4 && (t.front() == '[' || t.front() == '(')) {
      const auto comma = t.find(", ");
      b.lo = std::stod(t.substr(1, comma - 1));
      b.hi = std::stod(t.substr(comma + 2, t.size() - comma - 3));
      b.lo_inclusive = t.front() == '[';
      b.hi_inclusive = t.back() == ']';
    }
  } catch (const std::exception&) {
    return Bounds{};  // an unreadable text: no range points, the default only
  }
  return b;
}

// The ends and middle of a numeric declaration, inside its bounds (each
// candidate is checked against the declaration again before use).
std::vector<double> range_points(const ParamSpec& spec, double def) {
  const Bounds bounds = bounds_of(spec);
  const double lo = bounds.lo, hi = bounds.hi;
  const auto inside = [](double end, bool inclusive, double toward) {
    if (inclusive) return end;
    return end + (toward - end) * 1e-6 + (toward > end ? 1e-12 : -1e-12);
  };
  std::vector<double> out;
  if (std::isfinite(lo) && std::isfinite(hi)) {
    out = {inside(lo, bounds.lo_inclusive, hi), 0.5 * (lo + hi), inside(hi, bounds.hi_inclusive, lo)};
  } else if (std::isfinite(lo)) {
    const double far = lo + 100.0 * std::max(1.0, std::abs(def - lo));
    out = {inside(lo, bounds.lo_inclusive, far), 0.5 * (lo + far), far};
  } else if (std::isfinite(hi)) {
    const double far = hi - 100.0 * std::max(1.0, std::abs(hi - def));
    out = {far, 0.5 * (hi + far), inside(hi, bounds.hi_inclusive, far)};
  }
  return out;
}

}  // namespace

std::vector<ParamSet> parameter_sets(const ComponentInfo& info, int m, const Options& opt) {
  std::vector<ParamSet> sets{{"defaults", configured_params(info, m, opt)}};
  if (has_overrides(info, opt)) {
    sets.front().label = "the --set values";
    return sets;
  }
  const Params base = sets.front().params;  // a copy: sets grows below
  auto add = [&](const ParamSpec& spec, const Value& v) {
    if (!spec.check(v).empty()) return;
    if (base.has(spec.name()) && base.values().at(spec.name()) == v) return;
    Params p = base;
    p.set(spec.name(), v);
    const bool numeric = spec.type() != ParamType::Bool && spec.type() != ParamType::String;
    sets.push_back({spec.name() + " = " + softservo::to_string(v), std::move(p), numeric});
  };
  for (const auto& spec : info.params) {
    if (!base.has(spec.name())) continue;  // optional and absent: the component's own default path
    const Value& current = base.values().at(spec.name());
    switch (spec.type()) {
      case ParamType::Bool:
        add(spec, !std::get<bool>(current));
        break;
      case ParamType::String:
        for (const auto& choice : spec.allowed()) add(spec, choice);
        break;
      case ParamType::Int:
        for (double x : range_points(spec, double(std::get<std::int64_t>(current))))
          add(spec, std::int64_t(std::llround(x)));
        break;
      case ParamType::Double:
        for (double x : range_points(spec, std::get<double>(current))) add(spec, x);
        break;
      case ParamType::Doubles: {
        const auto& d = std::get<Doubles>(current);
        if (d.empty()) break;
        for (double x : range_points(spec, d.front())) add(spec, Doubles(d.size(), x));
        break;
      }
      case ParamType::Ints: {
        const auto& d = std::get<Ints>(current);
        if (d.empty()) break;
        for (double x : range_points(spec, double(d.front()))) add(spec, Ints(d.size(), std::llround(x)));
        break;
      }
      case ParamType::Strings:
      case ParamType::Matrix:
        break;  // free-form: the default only
    }
  }
  return sets;
}

bool has_overrides(const ComponentInfo& info, const Options& opt) {
  for (const auto& entry : opt.overrides)
    if (find_param(info, entry.first)) return true;
  return false;
}

Context make_context(const ComponentInfo& info, Params params, int task_dim, int feature_points, std::uint64_t seed,
                     int robot_dim) {
  Context ctx;
  ctx.params = std::move(params);
  ctx.instance = std::string(softservo::to_string(info.kind)) + " under test";
  // Relative paths a component reads resolve against the directory the kit
  // runs in (a robot given a peer: the peer's directory, robot_support.cpp).
  std::error_code ec;
  ctx.base_dir = std::filesystem::current_path(ec).string();
  if (ec) ctx.base_dir = ".";
  ctx.period = 0.004;
  ctx.seed = seed;
  ctx.task_dim = task_dim;
  ctx.feature_points = feature_points;
  ctx.log = Logger(ctx.instance, info.name);
  ctx.clock = Clock::Virtual;
  ctx.out_dir = scratch_output_dir();
  ctx.robot_dim = robot_dim;
  return ctx;
}

std::string Shape::describe() const {
  if (feature_points > 0) return fmt::format("n = {} points", feature_points);
  if (task_dim > 0) return fmt::format("m = {}", task_dim);
  return "its defaults";
}

Construction find_shape(const ComponentInfo& info, const Options& opt) {
  Construction out;
  std::vector<Shape> shapes = shapes_to_try(info.kind);
  if (info.kind == Kind::Feature && opt.points > 0) shapes = {Shape{0, opt.points}};
  for (const Shape& s : shapes) {
    std::string error;
    try {
      auto ctx = make_context(info, configured_params(info, s.task_dim, opt), s.task_dim, s.feature_points, opt.seed);
      std::unique_ptr<Component> obj = info.make(ctx);
      if (obj) {
        out.shape = s;
        return out;
      }
      error = "factory returned nothing";
    } catch (const std::exception& e) {
      error = e.what();
    } catch (...) {
      error = "unknown exception";
    }
    if (out.error.empty()) out.error = error;  // the first shape's error is the most telling
  }
  return out;
}

bool needs_world(const ComponentInfo& info, const std::string& construction_error) {
  if (has_trait(info, "needs-world")) return true;
  std::string lower = construction_error;
  std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return std::tolower(c); });
  return lower.find("world") != std::string::npos;
}

Matrix random_orthogonal(int m, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Matrix M(m, m);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) M(i, j) = g(rng);
  Eigen::HouseholderQR<Matrix> qr(M);
  return qr.householderQ() * Matrix::Identity(m, m);
}

Matrix random_plant(int m, double lo, double hi, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(lo, hi);
  Vector sigma(m);
  for (int i = 0; i < m; ++i) sigma(i) = u(rng);
  return random_orthogonal(m, rng) * sigma.asDiagonal() * random_orthogonal(m, rng).transpose();
}

Matrix random_plant(int m, int n, double lo, double hi, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(lo, hi);
  Vector sigma(n);
  for (int i = 0; i < n; ++i) sigma(i) = u(rng);
  const Matrix U = random_orthogonal(m, rng).leftCols(n);
  return U * sigma.asDiagonal() * random_orthogonal(n, rng).transpose();
}

const std::vector<std::pair<int, int>>& tall_shapes() {
  static const std::vector<std::pair<int, int>> shapes{{3, 1}, {4, 2}, {6, 2}, {5, 3}};
  return shapes;
}

bool allocation_counter_ready(Reporter& r, const std::string& check) {
  if (allocation_counter_works()) return true;
  r.skip(check, std::string("cannot count here: ") + allocation_counter_unavailable_reason());
  return false;
}

void report_allocations(Reporter& r, const std::string& check, const std::string& calls, long allocations, long frees,
                        std::size_t bytes) {
  const bool ok = allocations == 0 && frees == 0;
  r.verdict(ok, check,
            ok ? fmt::format("no heap call in {}", calls)
               : fmt::format("{} allocations ({} B) and {} frees in {}", allocations, bytes, frees, calls),
            "no malloc/calloc/realloc/free/aligned allocation in [loop] calls (counted at the C allocator on the "
            "calling thread, after one warm-up call)");
}

void report_acquisition_heap(Reporter& r, const std::string& check, const std::string& calls,
                             const AllocationCount& first, const AllocationCount& second) {
  // Growth in both halves is a leak; growth in one only is a one-off (a
  // worker thread of the library starting, a pool reaching its size).
  const bool ok = first.net_bytes <= 0 || second.net_bytes <= 0;
  const long allocations = first.allocations + second.allocations, frees = first.frees + second.frees;
  r.verdict(
      ok, check,
      allocations == 0 && frees == 0
          ? fmt::format("no heap call in {}", calls)
          : fmt::format("{} allocations and {} frees in {}; net heap growth {} B, then {} B{}", allocations, frees,
                        calls, first.net_bytes, second.net_bytes, ok ? "" : ": the heap grows with the calls"),
      "[acquire] calls return every heap byte they take: no net growth at the C allocator in at least one "
      "of two rounds of calls after warm-up; transient allocations inside the wrapped library are allowed");
}

std::string num(double x) {
  if (std::isnan(x)) return "nan";
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return fmt::format("{:.3g}", x);
}

}  // namespace softservo::conformance::detail
