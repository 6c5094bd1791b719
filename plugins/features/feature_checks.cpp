#include "features/feature_checks.hpp"

#include <softservo/error.hpp>

#include <string>

namespace softservo::features {

void require_points(const Context& ctx, int expected, const char* feature) {
  if (ctx.feature_points != expected)
    throw ConfigError("points", std::string("feature '") + feature + "' uses exactly " + std::to_string(expected) +
                                    " point(s), got " + std::to_string(ctx.feature_points));
}

void require_at_least_points(const Context& ctx, int minimum, const char* feature) {
  if (ctx.feature_points < minimum)
    throw ConfigError("points", std::string("feature '") + feature + "' needs at least " + std::to_string(minimum) +
                                    " point(s), got " + std::to_string(ctx.feature_points));
}

}  // namespace softservo::features
