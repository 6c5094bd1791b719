// Drawing with gnuplot (pngcairo): the pieces every figure of the host
// shares — the report's (figures.hpp) and a study's (sweep/study_figures.hpp).
#pragma once

#include <string>

namespace softservo::host {

// Writes `script` to `script_path` and runs gnuplot on it, which draws
// `png_path`; both are listed in their directory's manifest first
// (util/output_dir.hpp). Throws Error when gnuplot is missing or fails (the
// first line of its output in the message), OutputError when the script
// cannot be written or gnuplot left the PNG missing or empty (a full disk).
void run_gnuplot(const std::string& script, const std::string& script_path, const std::string& png_path);

// Writes a figure's data file whole (checked), listed in the manifest.
void write_figure_data(const std::string& path, const std::string& text);

// The first lines of a script that draws a w×h PNG into `png`.
std::string png_header(int w, int h, const std::string& png);

// Text inside a single-quoted gnuplot string.
std::string gnuplot_quote(const std::string& s);

}  // namespace softservo::host
