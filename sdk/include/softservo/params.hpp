// softservo/params.hpp — what one declared parameter is (ParamSpec), and the
// values the host resolved for a component (Params).
//
// A component declares its parameters with a settings struct
// (softservo/settings.hpp): each parameter once (name, type, default,
// allowed range or set, unit, one-line description), bound to the member it
// is read into. The host uses the declarations to validate the pipeline file
// (unknown key, wrong type, out of range: an error with file:line:column and
// a suggestion), to fill in defaults, to print `softservo inspect NAME`, and
// to write the resolved config. There is no other source of truth.
//
// SettingsSpec::field() returns the ParamSpec, whose builder calls (def,
// range, one_of, unit, doc, ...) are the properties below. The static
// factories (ParamSpec::number(...)) and the Params::get_* readers are the
// former way of declaring and reading, by name: deprecated, kept so that
// plugins written for them still build and load.
//
// Names may be dotted ("object.young_modulus"): the dots are TOML sub-tables
// of the component's table.
#pragma once

#include "softservo/error.hpp"

#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace softservo {

namespace detail {
struct Access;
}

#define SOFTSERVO_DEPRECATED_PARAMS \
  [[deprecated("declare a settings struct (softservo/settings.hpp) and read it with ctx.params.as<S>()")]]

enum class ParamType {
  Bool,     // true / false
  Int,      // integer
  Double,   // number (integers are accepted)
  String,   // text; optionally restricted to a set
  Doubles,  // array of numbers; optionally a single number broadcast (scalar_ok)
  Ints,     // array of integers
  Strings,  // array of texts
  Matrix,   // array of equal-length arrays of numbers (rows)
};

const char* to_string(ParamType t);

using Doubles = std::vector<double>;
using Ints = std::vector<std::int64_t>;
using Strings = std::vector<std::string>;
using Rows = std::vector<std::vector<double>>;
using Value = std::variant<bool, std::int64_t, double, std::string, Doubles, Ints, Strings, Rows>;

// One declared parameter, as SettingsSpec::field() returns it and refined
// fluently:
//   s.field("gain", &S::gain).def(0.01).range_open_closed(0, 1).doc("Broyden gain Γ (eq. 9)")
class ParamSpec {
 public:
  // Deprecated: a ParamSpec of a settings struct's member comes from
  // SettingsSpec::field(), which takes its type from the member.
  SOFTSERVO_DEPRECATED_PARAMS static ParamSpec boolean(std::string name) { return {std::move(name), ParamType::Bool}; }
  SOFTSERVO_DEPRECATED_PARAMS static ParamSpec integer(std::string name) { return {std::move(name), ParamType::Int}; }
  SOFTSERVO_DEPRECATED_PARAMS static ParamSpec number(std::string name) { return {std::move(name), ParamType::Double}; }
  SOFTSERVO_DEPRECATED_PARAMS static ParamSpec text(std::string name) { return {std::move(name), ParamType::String}; }
  SOFTSERVO_DEPRECATED_PARAMS static ParamSpec numbers(std::string name) {
    return {std::move(name), ParamType::Doubles};
  }
  SOFTSERVO_DEPRECATED_PARAMS static ParamSpec integers(std::string name) { return {std::move(name), ParamType::Ints}; }
  SOFTSERVO_DEPRECATED_PARAMS static ParamSpec texts(std::string name) { return {std::move(name), ParamType::Strings}; }
  SOFTSERVO_DEPRECATED_PARAMS static ParamSpec matrix(std::string name) { return {std::move(name), ParamType::Matrix}; }
  // Deprecated: SettingsSpec::alias(old_name, new_name) says the same.
  SOFTSERVO_DEPRECATED_PARAMS static ParamSpec deprecated_alias(std::string old_name, std::string new_name) {
    return alias(std::move(old_name), std::move(new_name));
  }

  // The value used when the pipeline file does not give one.
  ParamSpec& def(Value v) {
    default_ = std::move(v);
    presence_ = Presence::Defaulted;
    return *this;
  }
  // No default: the pipeline file must give it.
  ParamSpec& required() {
    default_.reset();
    presence_ = Presence::Required;
    return *this;
  }
  // No default, and it may be absent (the component handles absence).
  ParamSpec& optional() {
    default_.reset();
    presence_ = Presence::Optional;
    return *this;
  }
  // Numeric bounds, applied to every element of arrays and matrices.
  ParamSpec& range(double lo, double hi) { return bounds(lo, true, hi, true); }
  ParamSpec& range_open_closed(double lo, double hi) { return bounds(lo, false, hi, true); }
  ParamSpec& at_least(double lo) { return bounds(lo, true, kInf, true); }
  ParamSpec& above(double lo) { return bounds(lo, false, kInf, true); }
  ParamSpec& bounds(double lo, bool lo_inclusive, double hi, bool hi_inclusive) {
    lo_ = lo;
    hi_ = hi;
    lo_inclusive_ = lo_inclusive;
    hi_inclusive_ = hi_inclusive;
    return *this;
  }
  // Allowed values of a String (or of every element of Strings).
  ParamSpec& one_of(Strings allowed) {
    allowed_ = std::move(allowed);
    return *this;
  }
  // Exact element count of an array (rows of a matrix).
  ParamSpec& size(int n) {
    size_ = n;
    return *this;
  }
  // Doubles only: a single number is accepted and stored as a one-element
  // array; the component broadcasts it (e.g. a scalar damping C = c·I).
  ParamSpec& scalar_ok() {
    scalar_ok_ = true;
    return *this;
  }
  // Doubles only: one entry per task coordinate, or a single one for all of
  // them (implies scalar_ok). The host checks the count (1 or m) once the
  // features have fixed m, before any component is made, and reports a wrong
  // count at the key's file:line:col. An empty array is never accepted.
  ParamSpec& per_coordinate() {
    scalar_ok_ = true;
    per_coordinate_ = true;
    return *this;
  }
  // Doubles only: one entry per robot coordinate (x, u: n of them), or a
  // single one for all (implies per_coordinate; the host checks 1 or n once
  // the robots have fixed n). Without it a per_coordinate value counts task
  // coordinates (m). Since API minor 9.
  ParamSpec& per_robot_coordinate() {
    per_coordinate();
    robot_coordinate_ = true;
    return *this;
  }
  ParamSpec& unit(std::string u) {
    unit_ = std::move(u);
    return *this;
  }
  ParamSpec& doc(std::string d) {
    doc_ = std::move(d);
    return *this;
  }

  enum class Presence { Defaulted, Required, Optional };

  const std::string& name() const { return name_; }
  ParamType type() const { return type_; }
  Presence presence() const { return presence_; }
  const std::optional<Value>& default_value() const { return default_; }
  const Strings& allowed() const { return allowed_; }
  const std::string& unit() const { return unit_; }
  const std::string& doc() const { return doc_; }
  int size() const { return size_; }
  bool scalar_ok() const { return scalar_ok_; }
  bool per_coordinate() const { return per_coordinate_; }
  bool per_robot_coordinate() const { return robot_coordinate_; }
  bool is_alias() const { return alias_; }
  // The current name, for a former name (SettingsSpec::alias).
  const std::string& alias_of() const { return doc_; }
  bool has_bounds() const { return lo_ != -kInf || hi_ != kInf; }

  // "[0, 1]", "(0, 1]", ">= 0", "one of: a, b", or "any".
  std::string describe_range() const;
  // Empty when v is acceptable; otherwise why not, e.g.
  // "must be in (0, 1], got 1.5". Checks type, size, bounds and set.
  std::string check(const Value& v) const;

 private:
  friend struct detail::Access;
  static constexpr double kInf = std::numeric_limits<double>::infinity();
  ParamSpec(std::string name, ParamType type) : name_(std::move(name)), type_(type) {}
  // A former name of parameter `new_name` (declared in the same list). The
  // host accepts it, prints one `warning:` line with its file:line:col, and
  // uses the value for `new_name`; giving both is an error. Not listed by
  // `inspect` and not passed to the component.
  static ParamSpec alias(std::string old_name, std::string new_name) {
    ParamSpec s(std::move(old_name), ParamType::Bool);
    s.presence_ = Presence::Optional;
    s.alias_ = true;
    s.doc_ = std::move(new_name);
    return s;
  }
  std::string check_number(double x) const;

  std::string name_;
  ParamType type_;
  Presence presence_ = Presence::Required;
  std::optional<Value> default_;
  double lo_ = -kInf, hi_ = kInf;
  bool lo_inclusive_ = true, hi_inclusive_ = true;
  Strings allowed_;
  int size_ = -1;
  bool scalar_ok_ = false;
  bool per_coordinate_ = false;    // (in scalar_ok_'s padding: the layout is unchanged)
  bool alias_ = false;             // (likewise; doc_ holds the current name)
  bool robot_coordinate_ = false;  // (likewise)
  std::string unit_;
  std::string doc_;
};

// Renders a value as TOML would write it: 0.01, "text", [1.0, 2.0], [[1, 0], [0, 1]].
std::string to_string(const Value& v);

// The resolved values for one component instance: every declared parameter
// with a default is present; Optional ones may be absent. Values have already
// been checked against their ParamSpec by the host. A component reads them
// all at once into its settings struct: ctx.params.as<S>().
class Params {
 public:
  // All values at once, into a settings struct S that declares them with a
  // SettingsSpec (softservo/settings.hpp): S::spec().read(*this).
  template <class S>
  S as() const;

  bool has(const std::string& name) const { return values_.count(name) != 0; }
  // The value of `name` as the host resolved it, or nullptr.
  const Value* find(const std::string& name) const {
    auto it = values_.find(name);
    return it == values_.end() ? nullptr : &it->second;
  }
  void set(const std::string& name, Value v) { values_[name] = std::move(v); }
  const std::map<std::string, Value>& values() const { return values_; }

  // Deprecated readers by name; they throw ConfigError on a name that is
  // absent or of another type (a bug in the component, reported with the name).
  SOFTSERVO_DEPRECATED_PARAMS bool get_bool(const std::string& name) const { return get<bool>(name); }
  SOFTSERVO_DEPRECATED_PARAMS std::int64_t get_int(const std::string& name) const { return get<std::int64_t>(name); }
  SOFTSERVO_DEPRECATED_PARAMS double get_double(const std::string& name) const;  // accepts Int values too
  SOFTSERVO_DEPRECATED_PARAMS const std::string& get_string(const std::string& name) const {
    return get<std::string>(name);
  }
  SOFTSERVO_DEPRECATED_PARAMS Doubles get_doubles(const std::string& name) const;  // accepts Ints too
  SOFTSERVO_DEPRECATED_PARAMS const Ints& get_ints(const std::string& name) const { return get<Ints>(name); }
  SOFTSERVO_DEPRECATED_PARAMS const Strings& get_strings(const std::string& name) const { return get<Strings>(name); }
  SOFTSERVO_DEPRECATED_PARAMS const Rows& get_matrix(const std::string& name) const { return get<Rows>(name); }

 private:
  template <class T>
  const T& get(const std::string& name) const {
    auto it = values_.find(name);
    if (it == values_.end()) throw ConfigError(name, "parameter '" + name + "' has no value");
    if (auto* p = std::get_if<T>(&it->second)) return *p;
    throw ConfigError(name, "parameter '" + name + "' is read with the wrong type");
  }
  std::map<std::string, Value> values_;
};

}  // namespace softservo
