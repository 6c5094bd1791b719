// Numbers shown with the precision their unit deserves, for the overlay and
// the report: an angle error of 0.0031 rad must not print as 0.00, nor a
// pixel error as 12.3456789.
#pragma once

#include <string>
#include <vector>

namespace softservo::host {

// Decimals that resolve the unit's meaningful detail: px 2 (a subpixel
// tracker's resolution), rad 4 (0.006°), dimensionless 4, m 5 (10 µm), mm 3,
// deg 2; -1 for a unit not listed (then 4 significant digits).
int unit_decimals(const std::string& unit);

// `v` at its unit's precision, without the unit ("-0.0031").
std::string format_in_unit(double v, const std::string& unit);

// The unit as an axis label shows it in parentheses: "px", "rad",
// "dimensionless" for "" (features such as curvature are ratios).
std::string unit_text(const std::string& unit);

// Values with units, consecutive coordinates of one unit grouped:
// "[-1.23 4.56] px  [-0.0031] rad". `units` may be shorter than `values`
// (the rest are printed with 4 significant digits, no unit); at most
// `max_values` values are shown, then "...".
// `name_dimensionless`: write "dimensionless" after a group of unit "" (a
// table has the room; the overlay's one line has not).
std::string format_grouped(const std::vector<double>& values, const std::vector<std::string>& units,
                           std::size_t max_values = 8, bool name_dimensionless = false);

}  // namespace softservo::host
