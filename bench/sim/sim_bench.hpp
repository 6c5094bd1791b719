// What the simulator's benchmarks share: the loop thread's CPU clock (the
// machine is shared, so wall time alone is noisy) and the Context a sim
// component is built from, its parameters at their defaults but for a few.
#pragma once

#include "sim/world.hpp"
#include "softservo/component.hpp"

#include <ctime>
#include <initializer_list>
#include <utility>
#include <vector>

namespace softservo::sim::bench_support {

// CPU time of the calling thread, s.
inline double thread_cpu_s() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// A component's Context: `specs` at their defaults, `set` over them, `w` its world.
inline Context component_context(const std::vector<ParamSpec>& specs, World* w,
                                 std::initializer_list<std::pair<const char*, Value>> set = {}) {
  Context c;
  c.params = default_params(specs);
  for (const auto& [k, v] : set) c.params.set(k, v);
  c.world = w;
  return c;
}

}  // namespace softservo::sim::bench_support
