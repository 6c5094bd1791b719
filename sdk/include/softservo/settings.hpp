// softservo/settings.hpp — parameters declared once, as the members of a
// plain settings struct: the one way a component (and the host, for its own
// tables) declares its parameters and reads their values.
//
// Each declaration binds a name to a member; the member's C++ type fixes the
// ParamType, so the name is written once and a misspelt or mistyped read
// cannot compile:
//
//   struct GainSettings {
//     double gain = 0.01;
//     std::string initial;
//     std::optional<Rows> matrix;       // optional key: absent = nullopt
//     PerCoordinate v_slow;             // 1 or m numbers, checked by the host
//
//     static const SettingsSpec<GainSettings>& spec() {
//       static const auto s = [] {
//         SettingsSpec<GainSettings> s;
//         s.defaulted("gain", &GainSettings::gain).range_open_closed(0, 1).doc("Broyden gain");
//         s.field("initial", &GainSettings::initial).def("identity").one_of({"identity", "given"});
//         s.field("matrix", &GainSettings::matrix).doc("Â(0) when initial = \"given\"");
//         s.field("v_slow", &GainSettings::v_slow).def(Doubles{0.002}).doc("slow velocity");
//         return s;
//       }();
//       return s;
//     }
//   };
//
//   describe<MyEstimator>("name", "1.0.0", "...", GainSettings::spec())
//   MyEstimator(const Context& ctx) : s_(ctx.params.as<GainSettings>()) {}
//
// A default is written once: either in def() (the member's initialiser is
// then only a placeholder), or as the member's initialiser, which
// defaulted() declares as the default — for a struct that other code also
// default-constructs, such as the host's own tables.
//
// Member type          ParamType  notes
//   bool                 Bool
//   int, std::int64_t…   Int        read checks the value fits the member
//   double               Double
//   std::string          String
//   Doubles              Doubles
//   PerCoordinate        Doubles    declared per_coordinate(): 1 or m entries
//   Ints, vector<int>    Ints       read checks every value fits
//   Strings              Strings
//   Rows                 Matrix
//   std::optional<T>     as T       declared optional(); absent = nullopt
//
// A plain member declared optional() keeps its initial value when absent.
//
// field() returns the ParamSpec, so every other property (default, range,
// set, unit, doc) is set as in params.hpp. The list params() returns is what
// the host validates, fills in and prints (`softservo inspect`).
#pragma once

#include "softservo/error.hpp"
#include "softservo/params.hpp"
#include "softservo/types.hpp"

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace softservo {

// A value per task coordinate: one entry used for all m coordinates, or m
// entries. The host has checked the count before the component is made.
struct PerCoordinate {
  Doubles values;
  // The m entries (the single one repeated). Allocates: not for the loop.
  // `key` only names the value in the error a wrong count gives (which the
  // host's check makes unreachable for a declared key).
  Vector expand(int m, const std::string& key = "") const {
    if (values.size() == 1) return Vector::Constant(m, values[0]);
    if (static_cast<int>(values.size()) != m)
      throw ConfigError(
          key, key + " has " + std::to_string(values.size()) + " entries; needs 1 or m = " + std::to_string(m));
    return Eigen::Map<const Vector>(values.data(), m);
  }
};

namespace detail {

template <class T>
struct is_optional : std::false_type {};
template <class T>
struct is_optional<std::optional<T>> : std::true_type {
  using type = T;
};

template <class T>
constexpr bool is_int_member = std::is_integral_v<T> && !std::is_same_v<T, bool>;

// v as the integer member type T, refused (not wrapped) when it does not fit.
template <class T>
T narrow(std::int64_t v, const std::string& name) {
  bool fits = false;
  if constexpr (std::is_signed_v<T>)
    fits = v >= static_cast<std::int64_t>(std::numeric_limits<T>::min()) &&
           v <= static_cast<std::int64_t>(std::numeric_limits<T>::max());
  else
    fits = v >= 0 && static_cast<std::uint64_t>(v) <= static_cast<std::uint64_t>(std::numeric_limits<T>::max());
  if (!fits)
    throw ConfigError(name, name + " = " + std::to_string(v) + " is out of range (" +
                                std::to_string(std::numeric_limits<T>::min()) + " .. " +
                                std::to_string(std::numeric_limits<T>::max()) + ")");
  return static_cast<T>(v);
}

// What this header does by name, and a component only through its settings
// struct: make the ParamSpec of a member's type, and read a resolved value
// (the one reader; Params' deprecated get_* call it too). A read throws
// ConfigError naming the key when it has no value or one of another type (a
// bug in the declaration: the host checked every value against it).
struct Access {
  static ParamSpec make(std::string name, ParamType type) { return ParamSpec(std::move(name), type); }
  static ParamSpec alias(std::string old_name, std::string new_name) {
    return ParamSpec::alias(std::move(old_name), std::move(new_name));
  }

  template <class V>
  static const V& get(const Params& p, const std::string& name) {
    const Value* v = p.find(name);
    if (!v) throw ConfigError(name, "parameter '" + name + "' has no value");
    if (auto* x = std::get_if<V>(v)) return *x;
    throw ConfigError(name, "parameter '" + name + "' is read with the wrong type");
  }
  // A number; an integer is accepted.
  static double number(const Params& p, const std::string& name) {
    if (const Value* v = p.find(name))
      if (auto* i = std::get_if<std::int64_t>(v)) return static_cast<double>(*i);
    return get<double>(p, name);
  }
  // An array of numbers; integers, and a single number, are accepted.
  static Doubles numbers(const Params& p, const std::string& name) {
    if (const Value* v = p.find(name)) {
      if (auto* i = std::get_if<Ints>(v)) return Doubles(i->begin(), i->end());
      if (auto* d = std::get_if<double>(v)) return Doubles{*d};
      if (auto* i = std::get_if<std::int64_t>(v)) return Doubles{static_cast<double>(*i)};
    }
    return get<Doubles>(p, name);
  }
};

// The ParamSpec a member of type T declares (without optional()).
template <class T>
ParamSpec declare(std::string name) {
  if constexpr (std::is_same_v<T, bool>)
    return Access::make(std::move(name), ParamType::Bool);
  else if constexpr (is_int_member<T>)
    return Access::make(std::move(name), ParamType::Int);
  else if constexpr (std::is_floating_point_v<T>)
    return Access::make(std::move(name), ParamType::Double);
  else if constexpr (std::is_same_v<T, std::string>)
    return Access::make(std::move(name), ParamType::String);
  else if constexpr (std::is_same_v<T, Doubles>)
    return Access::make(std::move(name), ParamType::Doubles);
  else if constexpr (std::is_same_v<T, PerCoordinate>)
    return Access::make(std::move(name), ParamType::Doubles).per_coordinate();
  else if constexpr (std::is_same_v<T, Ints> || std::is_same_v<T, std::vector<int>>)
    return Access::make(std::move(name), ParamType::Ints);
  else if constexpr (std::is_same_v<T, Strings>)
    return Access::make(std::move(name), ParamType::Strings);
  else if constexpr (std::is_same_v<T, Rows>)
    return Access::make(std::move(name), ParamType::Matrix);
  else
    static_assert(sizeof(T) == 0, "no ParamType for this settings member type");
}

// Reads the value of `name` as T (present: the host filled it in).
template <class T>
T read(const Params& p, const std::string& name) {
  if constexpr (std::is_same_v<T, bool>)
    return Access::get<bool>(p, name);
  else if constexpr (std::is_same_v<T, std::int64_t>)
    return Access::get<std::int64_t>(p, name);
  else if constexpr (is_int_member<T>)
    return narrow<T>(Access::get<std::int64_t>(p, name), name);
  else if constexpr (std::is_floating_point_v<T>)
    return static_cast<T>(Access::number(p, name));
  else if constexpr (std::is_same_v<T, std::string>)
    return Access::get<std::string>(p, name);
  else if constexpr (std::is_same_v<T, Doubles>)
    return Access::numbers(p, name);
  else if constexpr (std::is_same_v<T, PerCoordinate>)
    return PerCoordinate{Access::numbers(p, name)};
  else if constexpr (std::is_same_v<T, Ints>)
    return Access::get<Ints>(p, name);
  else if constexpr (std::is_same_v<T, std::vector<int>>) {
    std::vector<int> out;
    for (auto v : Access::get<Ints>(p, name)) out.push_back(narrow<int>(v, name));
    return out;
  } else if constexpr (std::is_same_v<T, Strings>)
    return Access::get<Strings>(p, name);
  else
    return Access::get<Rows>(p, name);  // Rows
}

// A member's value as the Value its declaration holds (defaulted()).
template <class T>
Value to_value(const T& v) {
  if constexpr (std::is_same_v<T, bool> || std::is_same_v<T, std::string> || std::is_same_v<T, Doubles> ||
                std::is_same_v<T, Ints> || std::is_same_v<T, Strings> || std::is_same_v<T, Rows>)
    return v;
  else if constexpr (is_int_member<T>)
    return static_cast<std::int64_t>(v);
  else if constexpr (std::is_floating_point_v<T>)
    return static_cast<double>(v);
  else if constexpr (std::is_same_v<T, PerCoordinate>)
    return v.values;
  else if constexpr (std::is_same_v<T, std::vector<int>>)
    return Ints(v.begin(), v.end());
  else
    static_assert(sizeof(T) == 0, "no Value for this settings member type");
}

}  // namespace detail

// The declarations of settings struct S, in the order `inspect` lists them.
template <class S>
class SettingsSpec {
 public:
  // Declares parameter `name`, read into `member`. An std::optional member
  // is declared optional(); give it a def() and it is always present.
  template <class T>
  ParamSpec& field(std::string name, T S::*member) {
    using namespace detail;
    if constexpr (is_optional<T>::value) {
      using U = typename is_optional<T>::type;
      specs_.push_back(declare<U>(name).optional());
      readers_.push_back([member, name](const Params& p, S& s, const std::vector<ParamSpec>&) {
        if (p.has(name))
          s.*member = detail::read<U>(p, name);
        else
          s.*member = std::nullopt;
      });
    } else {
      specs_.push_back(declare<T>(name));
      // Declared optional() but not an std::optional: absent keeps the
      // member's initial value (e.g. an empty vector meaning "none").
      const std::size_t index = specs_.size() - 1;
      readers_.push_back([member, name, index](const Params& p, S& s, const std::vector<ParamSpec>& specs) {
        if (!p.has(name) && specs[index].presence() == ParamSpec::Presence::Optional) return;
        s.*member = detail::read<T>(p, name);
      });
    }
    return specs_.back();
  }

  // Declares parameter `name`, read into `member`, with the member's
  // initial value (its initialiser in S) as the default: the initialiser is
  // then the one place the default is written.
  template <class T>
  ParamSpec& defaulted(std::string name, T S::*member) {
    static_assert(!detail::is_optional<T>::value,
                  "an std::optional member starts empty: declare it with field(), and def() if it has a default");
    const S initial{};
    return field(std::move(name), member).def(detail::to_value(initial.*member));
  }

  // Declares every parameter of another settings struct, read into the
  // member `part` (parameters several components share, e.g. a tracker's
  // initial points).
  template <class Part>
  void include(Part S::*part, const SettingsSpec<Part>& spec) {
    for (const auto& p : spec.params()) specs_.push_back(p);
    readers_.push_back([part, spec](const Params& p, S& s, const std::vector<ParamSpec>&) { s.*part = spec.read(p); });
  }

  // Accepts `old_name` as a former spelling of `new_name`: the host takes
  // it with one `warning:` line at its file:line:col and hands the value to
  // the component as `new_name`; giving both is an error. `inspect` lists
  // only `new_name`.
  void alias(std::string old_name, std::string new_name) {
    specs_.push_back(detail::Access::alias(std::move(old_name), std::move(new_name)));
  }

  // The declarations, for describe<T>() (ComponentInfo::params) or a host table.
  const std::vector<ParamSpec>& params() const { return specs_; }

  // S from the resolved values. Throws ConfigError naming the key on a
  // value that is absent (a required, non-optional member without a value)
  // or does not fit the member.
  S read(const Params& p) const {
    S s{};
    for (const auto& r : readers_) r(p, s, specs_);
    return s;
  }

 private:
  std::vector<ParamSpec> specs_;
  std::vector<std::function<void(const Params&, S&, const std::vector<ParamSpec>&)>> readers_;
};

template <class S>
S Params::as() const {
  return S::spec().read(*this);
}

}  // namespace softservo
