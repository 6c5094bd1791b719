// A tracker's settings declared in named groups, one function a group (what
// is traced, how it is segmented, ...), each documented where it is
// written; the spec lists the parameters in the order of the groups.
#pragma once

#include "softservo/settings.hpp"

#include <initializer_list>

namespace softservo::trackers {

template <class S>
using SettingsGroup = void (*)(SettingsSpec<S>&);

// The spec of S: every group's fields, in order.
template <class S>
SettingsSpec<S> spec_of_groups(std::initializer_list<SettingsGroup<S>> groups) {
  SettingsSpec<S> s;
  for (const SettingsGroup<S> declare : groups) declare(s);
  return s;
}

}  // namespace softservo::trackers
