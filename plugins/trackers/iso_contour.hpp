// iso_contour.hpp — the outer iso-line of a smoothed region, traced by
// marching squares: sub-pixel vertices where the field crosses `level` on
// the lines between pixel centres.
//
// The `contour` tracker blurs its object's mask (0/1) with a small Gaussian
// and traces the line F = 0.5: on a straight edge that line lies where the
// step was (between the last object pixel centre and the first backdrop
// one), and the pixel staircase of an oblique edge is averaged away.
#pragma once

#include "outline_geometry.hpp"

#include <opencv2/core.hpp>

#include <cstddef>

namespace softservo::trackers {

// Traces the closed line F = level around the region met first by scanning
// row `seed_row` (then the rows further from it, alternately below and
// above) from the left: that crossing is on the region's outer boundary.
// F is CV_32F; values outside it count as below the level, so a region
// touching F's border is closed along it. Vertices are F's pixel
// coordinates plus `offset`, in the order walked (either orientation);
// `out` is cleared first. Saddle cells are resolved by the cell's mean.
// Returns false when nothing crosses the level or the line would exceed
// `max_vertices` (out is then left empty).
bool trace_outer_iso_line(const cv::Mat& F, float level, int seed_row, const outline::Point& offset,
                          std::size_t max_vertices, outline::Points& out);

}  // namespace softservo::trackers
