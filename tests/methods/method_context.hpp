// Builds the Context the host would hand a component: every declared
// parameter's default, then the test's overrides, each checked against its
// declaration exactly as the host checks a pipeline file.
#pragma once

#include <softservo/component.hpp>
#include <softservo/params.hpp>

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace softservo::testing {

inline Context method_context(const std::vector<ParamSpec>& specs, const std::map<std::string, Value>& overrides = {},
                              int task_dim = 2, int feature_points = 0, double period = 0.004, std::uint64_t seed = 1) {
  Context ctx;
  for (const auto& spec : specs)
    if (spec.default_value()) ctx.params.set(spec.name(), *spec.default_value());
  for (const auto& [name, value] : overrides) {
    const ParamSpec* spec = nullptr;
    for (const auto& s : specs)
      if (s.name() == name) spec = &s;
    if (!spec) throw std::logic_error("test sets undeclared parameter '" + name + "'");
    if (auto why = spec->check(value); !why.empty())
      throw std::logic_error("test value of '" + name + "' rejected: " + why);
    ctx.params.set(name, value);
  }
  ctx.instance = "test";
  ctx.period = period;
  ctx.seed = seed;
  ctx.task_dim = task_dim;
  ctx.feature_points = feature_points;
  return ctx;
}

}  // namespace softservo::testing
