// initial_points.hpp — where a tracker's k points come from at init().
//
// Either the pipeline gives them (`initial_points = [[u, v], ...]`, pixels), or they
// are the dots found in the first frame, sorted in a documented order so that
// index i means the same marker every run:
//   "rows"    — top to bottom, then left to right: dots whose v differ by at
//               most `row_tolerance` px form one row (reading order);
//   "columns" — left to right, then top to bottom, same grouping on u;
//   "u"       — by u only;  "v" — by v only.
// When the first frame shows more dots than `count` (a dark speck of
// texture, a gap at a gripper), `keep = "roundest"` keeps the `count` dots
// closest to a disc (the smallest elongation, blob_detector.hpp) — which a
// printed marker is, at any camera roll — instead of failing. That is what
// lets a task start on its markers wherever the camera puts them, rather
// than on fixed pixels that a rolled camera moves onto plain texture.
#pragma once

#include "blob_detector.hpp"

#include "softservo/settings.hpp"

#include <opencv2/core.hpp>

#include <optional>
#include <string>
#include <vector>

namespace softservo::trackers {

// Sorts pts in place in `order` (one of the names above; throws ConfigError
// on another).
void sort_points(std::vector<cv::Point2d>& pts, const std::string& order, double row_tolerance);

// The settings every vision tracker shares: where its points come from
// (initial_points, count, order, row_tolerance) ...
struct InitialPointSettings {
  std::optional<Rows> initial_points;  // [[u, v], ...] px; absent = found in the first frame
  std::optional<int> count;
  std::string order;
  std::string keep;  // "all" or "roundest" (with count): which of the found dots start
  double row_tolerance = 20.0;
  static const SettingsSpec<InitialPointSettings>& spec();
};

// ... and what its dots look like (the detector's options).
struct BlobSettings {
  std::string polarity;
  int threshold = 70;
  Doubles color;
  double color_tolerance = 60.0;
  int min_area = 5;
  int max_area = 2000;
  static const SettingsSpec<BlobSettings>& spec();
  BlobOptions options() const;  // throws ConfigError on max_area < min_area
};

// k as the config fixes it before any frame: the rows of `initial_points`,
// else `count`, else -1 (the first frame decides).
int expected_point_count(const InitialPointSettings& s);

// The initial points: `initial_points` when given (k = its row count,
// checked against `count` when that is given too), else the dots the
// detector finds in `image`, sorted by `order`; throws Error "found 3
// markers, expected 5" when `count` is given and differs, or when none is
// found.
std::vector<cv::Point2d> initial_points(const InitialPointSettings& s, const BlobSettings& blobs, const cv::Mat& image,
                                        BlobDetector& detector, const std::string& who);

}  // namespace softservo::trackers
