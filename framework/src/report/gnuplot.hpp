// Drawing with gnuplot (pngcairo): the pieces every figure of the host
// shares — the report's (figures.hpp) and a study's (sweep/study_figures.hpp).
#pragma once

#include <string>

namespace softservo::host {

// Writes `script` to `script_path` and runs gnuplot on it. Throws Error when
// gnuplot is missing or fails (with the start of its output).
void run_gnuplot(const std::string& script, const std::string& script_path);

// The first lines of a script that draws a w×h PNG into `png`.
std::string png_header(int w, int h, const std::string& png);

// Text inside a single-quoted gnuplot string.
std::string gnuplot_quote(const std::string& s);

}  // namespace softservo::host
