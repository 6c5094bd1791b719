// softservo/kinds.hpp — the component kinds: one row each, and the only list
// of them. Everything that needs to know what a kind is reads this table:
// the pipeline file reader (which tables exist, single or array, required or
// not), the pipeline builder (in which order the kinds are made), `softservo
// plugins` and `inspect` (the kind's name), `softservo new-plugin` (which
// kinds it writes a skeleton of) and the conformance kit (the checks of each
// kind).
//
// A reader that does something different per kind does not keep a list of
// its own: it writes one overload per interface, f(KindTag<Camera>),
// f(KindTag<Tracker>), ..., and reaches them through for_each_kind() or
// visit_kind(). A row added here without its overload there does not
// compile. Adding a kind is therefore: its row below, its interface header
// (a class deriving from Component), its conformance suite and its scaffold
// (framework/src/scaffold/templates/<name>/), and the host's overloads the
// compiler asks for.
#pragma once

#include <array>
#include <cstddef>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>

namespace softservo {

// The kinds' numbers cross the plugin ABI (ComponentInfo::kind): a new kind
// is appended, never renumbered. Their order here means nothing else; the
// table's order below is the one every reader uses.
enum class Kind { Camera, Tracker, Feature, Estimator, Controller, Robot, World, Observer };  // Observer: API minor 3

class World;
class Camera;
class Tracker;
class Feature;
class Estimator;
class Controller;
class Robot;
class Observer;

// Keys of a kind's table that the host reads itself (a constant list).
struct KeyList {
  const std::string_view* first = nullptr;
  std::size_t count = 0;
  constexpr const std::string_view* begin() const { return first; }
  constexpr const std::string_view* end() const { return first + count; }
  constexpr std::size_t size() const { return count; }
  constexpr bool empty() const { return count == 0; }
};

// What every reader needs to know about one kind.
struct KindRow {
  Kind kind;
  // A contract: the first word of each line of `softservo plugins`, the
  // KIND of `softservo new-plugin KIND`, the noun of messages ("unknown
  // feature 'x'", "'x' is a feature, not a robot").
  std::string_view name;
  // A contract: the pipeline file's table of this kind, written [table]
  // when single, [[table]] when an array (one element per component, in
  // file order).
  std::string_view table;
  bool array;
  // A pipeline needs this table (an array: with at least one element).
  bool required;
  // Keys of the kind's table that the host reads itself besides `plugin`
  // (which every table has): a component of the kind may not declare them.
  KeyList host_keys;
  // `softservo new-plugin` writes a skeleton of this kind.
  bool scaffold;
};

// A row with its SDK interface, the class every component of the kind
// derives from (only named here: no interface header is needed).
template <class I>
struct TypedKindRow {
  using Interface = I;
  KindRow row;
};

// [[features]]: which tracked points the block uses, and its η*.
inline constexpr std::string_view kFeatureHostKeyNames[] = {"points", "target"};
inline constexpr KeyList kFeatureKeys{kFeatureHostKeyNames, 2};

// The table. Its order is the order the host builds a pipeline in, and the
// order listings name the kinds in: the world first (the sim components
// share it), the features before everything that needs the task dimension
// m (their blocks add up to it), the robots last of the loop's kinds, the
// observers (which watch the loop, and nothing in it depends on) after all.
// (Positional, not designated, initialisers: plugins may build as C++17.)
// clang-format off
inline constexpr std::tuple kKindTable{
  //           interface    kind              name          table         array  required  host keys      scaffold
  TypedKindRow<World>     {{Kind::World,      "world",      "world",      false, false,    {},            false}},
  TypedKindRow<Camera>    {{Kind::Camera,     "camera",     "camera",     false, false,    {},            true}},
  TypedKindRow<Tracker>   {{Kind::Tracker,    "tracker",    "tracker",    false, true,     {},            true}},
  TypedKindRow<Feature>   {{Kind::Feature,    "feature",    "features",   true,  true,     kFeatureKeys,  true}},
  TypedKindRow<Estimator> {{Kind::Estimator,  "estimator",  "estimator",  false, true,     {},            true}},
  TypedKindRow<Controller>{{Kind::Controller, "controller", "controller", false, true,     {},            true}},
  TypedKindRow<Robot>     {{Kind::Robot,      "robot",      "robots",     true,  true,     {},            true}},
  TypedKindRow<Observer>  {{Kind::Observer,   "observer",   "observers",  true,  false,    {},            true}},
};
// clang-format on

inline constexpr std::size_t kKindCount = std::tuple_size_v<std::remove_const_t<decltype(kKindTable)>>;

// The rows alone, in the table's order, for readers that need no interface.
inline constexpr std::array<KindRow, kKindCount> kKinds =
    std::apply([](const auto&... r) { return std::array<KindRow, kKindCount>{r.row...}; }, kKindTable);

// The row of a kind, or nullptr for a value no row has (a component of a
// newer SDK or a corrupt one: the host refuses it at load).
constexpr const KindRow* find_kind(Kind k) {
  for (const KindRow& r : kKinds)
    if (r.kind == k) return &r;
  return nullptr;
}
// The row of that name ("feature"), or nullptr.
constexpr const KindRow* find_kind(std::string_view name) {
  for (const KindRow& r : kKinds)
    if (r.name == name) return &r;
  return nullptr;
}

namespace detail {

template <std::size_t I>
using InterfaceAt = typename std::tuple_element_t<I, std::remove_const_t<decltype(kKindTable)>>::Interface;

template <class I, std::size_t... J>
constexpr std::size_t row_index_of(std::index_sequence<J...>) {
  std::size_t at = kKindCount;
  ((std::is_same_v<I, InterfaceAt<J>> ? (at = J, 0) : 0), ...);
  return at;
}

constexpr bool rows_are_sound() {
  for (std::size_t i = 0; i < kKindCount; ++i) {
    if (static_cast<std::size_t>(kKinds[i].kind) >= kKindCount) return false;
    if (kKinds[i].name.empty() || kKinds[i].table.empty()) return false;
    for (std::size_t j = 0; j < i; ++j)
      if (kKinds[j].kind == kKinds[i].kind || kKinds[j].name == kKinds[i].name || kKinds[j].table == kKinds[i].table)
        return false;
  }
  return true;
}
static_assert(rows_are_sound(), "every Kind needs exactly one row, with a name and a table of its own");

}  // namespace detail

// Names one kind by its interface in overloads: f(KindTag<Feature>).
template <class I>
struct KindTag {
  using Interface = I;
  static constexpr std::size_t index = detail::row_index_of<I>(std::make_index_sequence<kKindCount>{});
  static_assert(index < kKindCount, "not the interface of a row of softservo/kinds.hpp");
  static constexpr const KindRow& row = kKinds[index];
  static constexpr Kind kind = row.kind;
};

namespace detail {

template <class F, std::size_t... J>
constexpr void for_each_row(F& f, std::index_sequence<J...>) {
  (f(KindTag<InterfaceAt<J>>{}), ...);
}

}  // namespace detail

// Calls f(KindTag<I>{}) for every row, in the table's order.
template <class F>
constexpr void for_each_kind(F&& f) {
  detail::for_each_row(f, std::make_index_sequence<kKindCount>{});
}

namespace detail {

template <std::size_t J, class F>
constexpr decltype(auto) visit_from(Kind k, F& f) {
  if constexpr (J + 1 == kKindCount) {
    return f(KindTag<InterfaceAt<J>>{});
  } else {
    if (kKinds[J].kind == k) return f(KindTag<InterfaceAt<J>>{});
    return visit_from<J + 1>(k, f);
  }
}

}  // namespace detail

// f(KindTag<I>{}) for the row of `k`, which must have one (find_kind(k) is
// not null: the host refuses a component of any other value at load); every
// overload f reaches returns the same type.
template <class F>
constexpr decltype(auto) visit_kind(Kind k, F&& f) {
  return detail::visit_from<0>(k, f);
}

}  // namespace softservo
