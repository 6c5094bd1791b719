// DIR/summary.md and the figures of a study, from its results table.
#pragma once

#include "sweep/results_table.hpp"

#include <string>

namespace softservo::host {

// Writes out_dir/summary.md (totals, a table per varied key, the figures,
// and every failure with the command that reproduces it) and the PNGs.
// Returns the path of summary.md. Throws Error when gnuplot fails.
std::string write_study_report(const ResultsTable& t, const std::string& title, const std::string& out_dir);

}  // namespace softservo::host
