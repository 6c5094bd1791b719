// softservo/settings.hpp — parameters declared once, as the members of a
// plain settings struct.
//
// Each declaration binds a name to a member; the member's C++ type fixes the
// ParamType, so the name is written once and a misspelt or mistyped read
// cannot compile:
//
//   struct GainSettings {
//     double gain = 0;
//     std::string initial;
//     std::optional<Rows> matrix;       // optional key: absent = nullopt
//     PerCoordinate v_slow;             // 1 or m numbers, checked by the host
//
//     static const SettingsSpec<GainSettings>& spec() {
//       static const auto s = [] {
//         SettingsSpec<GainSettings> s;
//         s.field("gain", &GainSettings::gain).def(0.01).range_open_closed(0, 1).doc("Broyden gain");
//         s.field("initial", &GainSettings::initial).def("identity").one_of({"identity", "given"});
//         s.field("matrix", &GainSettings::matrix).doc("Â(0) when initial = \"given\"");
//         s.field("v_slow", &GainSettings::v_slow).def(Doubles{0.002}).doc("slow velocity");
//         return s;
//       }();
//       return s;
//     }
//   };
//
//   describe<MyEstimator>("name", "1.0.0", "...", GainSettings::spec().params())
//   MyEstimator(const Context& ctx) : s_(ctx.params.as<GainSettings>()) {}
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
// the host validates, fills in and prints (`softservo inspect`); the old
// ParamSpec list + Params::get_* API keeps working beside it.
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

namespace settings_detail {

template <class T>
struct is_optional : std::false_type {};
template <class T>
struct is_optional<std::optional<T>> : std::true_type {
  using type = T;
};

template <class T>
constexpr bool is_int_member = std::is_integral_v<T> && !std::is_same_v<T, bool>;

// The ParamSpec a member of type T declares (without optional()).
template <class T>
ParamSpec declare(std::string name) {
  if constexpr (std::is_same_v<T, bool>)
    return ParamSpec::boolean(std::move(name));
  else if constexpr (is_int_member<T>)
    return ParamSpec::integer(std::move(name));
  else if constexpr (std::is_floating_point_v<T>)
    return ParamSpec::number(std::move(name));
  else if constexpr (std::is_same_v<T, std::string>)
    return ParamSpec::text(std::move(name));
  else if constexpr (std::is_same_v<T, Doubles>)
    return ParamSpec::numbers(std::move(name));
  else if constexpr (std::is_same_v<T, PerCoordinate>)
    return ParamSpec::numbers(std::move(name)).per_coordinate();
  else if constexpr (std::is_same_v<T, Ints> || std::is_same_v<T, std::vector<int>>)
    return ParamSpec::integers(std::move(name));
  else if constexpr (std::is_same_v<T, Strings>)
    return ParamSpec::texts(std::move(name));
  else if constexpr (std::is_same_v<T, Rows>)
    return ParamSpec::matrix(std::move(name));
  else
    static_assert(sizeof(T) == 0, "no ParamType for this settings member type");
}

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

// Reads the value of `name` as T (present: the host filled it in).
template <class T>
T read(const Params& p, const std::string& name) {
  if constexpr (std::is_same_v<T, bool>)
    return p.get_bool(name);
  else if constexpr (std::is_same_v<T, std::int64_t>)
    return p.get_int(name);
  else if constexpr (is_int_member<T>)
    return narrow<T>(p.get_int(name), name);
  else if constexpr (std::is_floating_point_v<T>)
    return static_cast<T>(p.get_double(name));
  else if constexpr (std::is_same_v<T, std::string>)
    return p.get_string(name);
  else if constexpr (std::is_same_v<T, Doubles>)
    return p.get_doubles(name);
  else if constexpr (std::is_same_v<T, PerCoordinate>)
    return PerCoordinate{p.get_doubles(name)};
  else if constexpr (std::is_same_v<T, Ints>)
    return p.get_ints(name);
  else if constexpr (std::is_same_v<T, std::vector<int>>) {
    std::vector<int> out;
    for (auto v : p.get_ints(name)) out.push_back(narrow<int>(v, name));
    return out;
  } else if constexpr (std::is_same_v<T, Strings>)
    return p.get_strings(name);
  else
    return p.get_matrix(name);  // Rows
}

}  // namespace settings_detail

// The declarations of settings struct S, in the order `inspect` lists them.
template <class S>
class SettingsSpec {
 public:
  // Declares parameter `name`, read into `member`. An std::optional member
  // is declared optional(); give it a def() and it is always present.
  template <class T>
  ParamSpec& field(std::string name, T S::*member) {
    using namespace settings_detail;
    if constexpr (is_optional<T>::value) {
      using U = typename is_optional<T>::type;
      specs_.push_back(declare<U>(name).optional());
      readers_.push_back([member, name](const Params& p, S& s, const std::vector<ParamSpec>&) {
        if (p.has(name))
          s.*member = settings_detail::read<U>(p, name);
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
        s.*member = settings_detail::read<T>(p, name);
      });
    }
    return specs_.back();
  }

  // Declares every parameter of another settings struct, read into the
  // member `part` (parameters several components share, e.g. a tracker's
  // initial points).
  template <class Part>
  void include(Part S::*part, const SettingsSpec<Part>& spec) {
    for (const auto& p : spec.params()) specs_.push_back(p);
    readers_.push_back([part, spec](const Params& p, S& s, const std::vector<ParamSpec>&) { s.*part = spec.read(p); });
  }

  // Accepts `old_name` as a deprecated spelling of `new_name` (see
  // ParamSpec::deprecated_alias).
  void alias(std::string old_name, std::string new_name) {
    specs_.push_back(ParamSpec::deprecated_alias(std::move(old_name), std::move(new_name)));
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
