#include "run/point_filter.hpp"

#include "softservo/error.hpp"

#include <cmath>
#include <numbers>

namespace softservo::host {

double PointFilter::default_cutoff(double period) { return std::log(2.0) / (2.0 * std::numbers::pi * period); }

PointFilter::PointFilter(double period, double cutoff_hz) : period_(period) {
  if (!(period > 0)) throw ConfigError("period", "point filter: the period must be > 0");
  cutoff_ = cutoff_hz > 0 ? cutoff_hz : default_cutoff(period);
  filter_.configure(0, cutoff_, period_);
}

void PointFilter::reset(int k) { filter_.configure(2 * k, cutoff_, period_); }

void PointFilter::apply(PointSet& s) {
  if (2 * s.size() != filter_.size()) reset(s.size());
  for (int i = 0; i < s.size(); ++i) {
    if (!s.valid[i]) {
      // Lost: when it is found again it restarts from that measurement.
      filter_.restart(2 * i);
      filter_.restart(2 * i + 1);
      continue;
    }
    for (int c = 2 * i; c < 2 * i + 2; ++c) s.uv[c] = filter_.filter(c, s.uv[c]);
  }
}

}  // namespace softservo::host
