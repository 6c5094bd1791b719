// Internal helpers shared by the per-kind checks: reporting, building a
// component from its declared defaults, and small numeric utilities.
#pragma once

#include "softservo/conformance/allocation_counter.hpp"
#include "softservo/conformance/conformance.hpp"
#include "softservo/plugin.hpp"

#include <fmt/format.h>

#include <memory>
#include <optional>
#include <random>
#include <string>

namespace softservo::conformance::detail {

// The period every check steps a component at: the paper's 4 ms control
// cycle (Section V), the host's default.
inline constexpr double kDt = 0.004;
// An estimator has converged when ‖Â − A‖_F / ‖A‖_F is below this.
inline constexpr double kConvergedRelError = 0.05;

// Reports the results of one component.
class Reporter {
 public:
  Reporter(const ComponentInfo& info, const Sink& sink) : name_(info.name), sink_(sink) {}
  void pass(const std::string& check, std::string measured, std::string expected) {
    emit(check, Outcome::Pass, std::move(measured), std::move(expected));
  }
  void fail(const std::string& check, std::string measured, std::string expected) {
    emit(check, Outcome::Fail, std::move(measured), std::move(expected));
  }
  void skip(const std::string& check, std::string why) { emit(check, Outcome::Skip, "", std::move(why)); }
  // PASS when ok, else FAIL, with the same texts.
  void verdict(bool ok, const std::string& check, std::string measured, std::string expected) {
    emit(check, ok ? Outcome::Pass : Outcome::Fail, std::move(measured), std::move(expected));
  }
  bool failed() const { return failed_; }

 private:
  void emit(const std::string& check, Outcome o, std::string measured, std::string expected) {
    if (o == Outcome::Fail) failed_ = true;
    sink_(Result{name_, check, o, std::move(measured), std::move(expected)});
  }
  std::string name_;
  const Sink& sink_;
  bool failed_ = false;
};

bool has_trait(const ComponentInfo& info, const std::string& trait);
const ParamSpec* find_param(const ComponentInfo& info, const std::string& name);

// A value of spec's type that spec accepts: its default, else a small
// in-range value (1 where allowed), the first allowed text, an identity
// matrix of size m for matrices. `m` is the task dimension being tried.
Value sample_value(const ParamSpec& spec, int m);
// A value spec must refuse (outside its range, not in its set, wrong size,
// or of the wrong type), with a few words saying which.
std::pair<Value, std::string> bad_value(const ParamSpec& spec);

// Every declared parameter with a value: defaults, and sample_value() for
// required ones. `synthesized` receives the names of the latter.
Params default_params(const ComponentInfo& info, int m, std::vector<std::string>* synthesized = nullptr);
// default_params() with the author's overrides (Options::overrides) for the
// keys this component declares.
Params configured_params(const ComponentInfo& info, int m, const Options& opt,
                         std::vector<std::string>* synthesized = nullptr);
// Parameter sets drawn from the declarations: the configured defaults, then
// one set per alternative value of one parameter — every other choice of a
// choice (text one_of) parameter, the other value of a bool, and the ends and
// middle of each numeric range (a half-open range: its end and a far value).
// Only the configured defaults when the author gave --set values. `label`
// says what differs from the defaults ("mode = \"norm\"").
struct ParamSet {
  std::string label;
  Params params;
  bool numeric = false;  // varies a number (range end or middle), not a choice
};
std::vector<ParamSet> parameter_sets(const ComponentInfo& info, int m, const Options& opt);
// True when the author set a key this component declares.
bool has_overrides(const ComponentInfo& info, const Options& opt);

// robot_dim 0: n = m (a square task).
Context make_context(const ComponentInfo& info, Params params, int task_dim, int feature_points, std::uint64_t seed,
                     int robot_dim = 0);

// Makes a T from ctx; on failure returns null and sets `error` to the reason.
template <class T>
std::unique_ptr<T> make_as(const ComponentInfo& info, const Context& ctx, std::string& error) {
  try {
    std::unique_ptr<Component> obj = info.make(ctx);
    if (!obj) {
      error = "factory returned nothing";
      return nullptr;
    }
    auto* typed = dynamic_cast<T*>(obj.get());
    if (!typed) {
      error = "factory made an object of another kind";
      return nullptr;
    }
    static_cast<void>(obj.release());  // typed, the same object, is its owner now
    return std::unique_ptr<T>(typed);
  } catch (const std::exception& e) {
    error = e.what();
  } catch (...) {
    error = "unknown exception";
  }
  return nullptr;
}

// The dimensions a component is tried at: the first that constructs wins.
// For features, `n` points; for estimators, controllers and observers, m; else 0.
struct Shape {
  int task_dim = 0;
  int feature_points = 0;
  std::string describe() const;
};
// The shapes a component of `kind` is tried at, in order (suites.cpp).
std::vector<Shape> shapes_to_try(Kind kind);

// The first shape at which the default config constructs, or the last error.
struct Construction {
  std::optional<Shape> shape;
  std::string error;
};
Construction find_shape(const ComponentInfo& info, const Options& opt);

// Components that need a [world]: declared, or said so by their error.
bool needs_world(const ComponentInfo& info, const std::string& construction_error);

// Random matrices for plants.
Matrix random_orthogonal(int m, std::mt19937_64& rng);
// U diag(σ) Vᵀ with σ uniform in [lo, hi].
Matrix random_plant(int m, double lo, double hi, std::mt19937_64& rng);
// The same m × n (m ≥ n): U with n orthonormal columns, σ uniform in [lo, hi].
Matrix random_plant(int m, int n, double lo, double hi, std::mt19937_64& rng);
// The shapes (m, n), m > n, every estimator and control law is also tried
// at, besides its square one: a value per axis and up to three per axis.
const std::vector<std::pair<int, int>>& tall_shapes();

std::string num(double x);  // compact: 3 significant digits, 1.2e-05 style for small

// One check: its id, what passing it proves (for --list), and its body.
// Each runs in its own child process (isolate.hpp); `shape` is where the
// component constructed. A body emits results under its own name, and under
// `also` when it judges a second point from the same measurement (camera
// frames and their timestamps): --list shows both.
using CheckFn = void (*)(const ComponentInfo& info, const Shape& shape, const Options& opt, Reporter& r);
struct Check {
  const char* name;
  const char* proves;
  CheckFn run;
  const char* also = nullptr;
  const char* also_proves = nullptr;
};

// The per-kind checks (one file each), in the order they run.
std::vector<Check> feature_checks();
std::vector<Check> estimator_checks();
std::vector<Check> controller_checks();
std::vector<Check> controller_tall_checks();  // m > n
std::vector<Check> estimator_tall_checks();   // m > n
std::vector<Check> tracker_checks();
std::vector<Check> camera_checks();
std::vector<Check> robot_checks();
// The robot checks that need the author's peer (robot_peer_checks.cpp).
std::vector<Check> robot_peer_checks();
std::vector<Check> observer_checks();
// The checks of `kind` (suites.cpp: one suite per row of softservo/kinds.hpp);
// none for a value no row has.
std::vector<Check> kind_checks(Kind kind);

// The checks every kind shares: before construction (declarations only)...
std::vector<Check> declaration_checks();
// ...and after it (leaks, log_values without allocation).
std::vector<Check> lifecycle_checks();

// The no-allocation verdict of a `[loop]` call: SKIP when this process
// cannot count (sanitized build), else PASS on zero heap calls.
void report_allocations(Reporter& r, const std::string& check, const std::string& calls, long allocations, long frees,
                        std::size_t bytes);
// The acquisition rule of Camera::grab and Tracker::track ([acquire],
// softservo/component.hpp): transient heap calls inside the wrapped library
// are allowed, a net growth of the heap is not. `first` and `second` count
// two equal rounds of calls.
void report_acquisition_heap(Reporter& r, const std::string& check, const std::string& calls,
                             const AllocationCount& first, const AllocationCount& second);
// False (and a SKIP for `check`) when the counter cannot see allocations here.
bool allocation_counter_ready(Reporter& r, const std::string& check);

}  // namespace softservo::conformance::detail
