// A study's figures (gnuplot PNGs): per varied key, the convergence rate and
// the median converge time at each of its values, one bar per group.
#pragma once

#include "sweep/axis_stats.hpp"

#include <string>

namespace softservo::host {

// Writes out_dir/axis_<key>.png (and its .dat and .gp); returns the file
// name. Throws Error when gnuplot fails.
std::string plot_axis(const AxisStats& a, const std::string& out_dir);

}  // namespace softservo::host
