// The report's figures, drawn by gnuplot (pngcairo) from data files the
// report writes next to them (NAME.dat, and the script NAME.gp, kept so a
// reader can restyle a figure). Styles follow the paper's figures; every
// axis carries the unit of what it shows (RunData::eta_unit / x_unit).
#pragma once

#include "report/run_data.hpp"

#include <string>
#include <vector>

namespace softservo::host {

// Each returns the PNG file name (relative to out_dir). Throws Error when
// gnuplot is missing or fails.
//   Figs. 8 and 10: the image-plane error trajectories (Δμ, Δν) of the runs
//   whose first two coordinates are an image point's (image_plane()), at
//   equal aspect. Up to kRunsPerPanel runs of one task share one plot; more
//   runs or several tasks give one panel per task (runs of a task told
//   apart by their directory).
std::string plot_error_trajectories(const std::vector<RunData>& runs, const std::string& out_dir,
                                    const std::string& file = "error_trajectory.png");
constexpr std::size_t kRunsPerPanel = 6;
//   Figs. 12, 13, 16, 17: |Δη_i| over time, one panel per coordinate, each
//   in its own unit, with the task tolerance.
std::string plot_error_magnitudes(const RunData& run, const std::string& out_dir);
//   Every coordinate of a task that is not one image point, normalised so
//   that mixed units share one axis: Δη_i(t) / |Δη_i(0)| (1 at the start,
//   0 at the target).
std::string plot_normalised_errors(const RunData& run, const std::string& out_dir);
//   Fig. 9: measured flow η̇_i against the estimated flow z_i = (Â ẋ)_i.
std::string plot_flow(const RunData& run, const std::string& out_dir);

// True when the first two error coordinates are an image point's (Δμ, Δν):
// both in px (unknown units: assumed so).
bool image_plane(const RunData& r);

// A name usable in file names ("point-2dof B2" -> "point-2dof_B2").
std::string file_stem(const std::string& name);

}  // namespace softservo::host
