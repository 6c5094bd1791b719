#include "initial_points.hpp"

#include "softservo/error.hpp"

#include <algorithm>

namespace softservo::trackers {

namespace {
// Groups points whose `major` coordinate is within tol of the group's first
// into one line, lines in increasing major, points in a line by minor.
void sort_grouped(std::vector<cv::Point2d>& pts, bool rows, double tol) {
  auto major = [rows](const cv::Point2d& p) { return rows ? p.y : p.x; };
  auto minor = [rows](const cv::Point2d& p) { return rows ? p.x : p.y; };
  std::sort(pts.begin(), pts.end(), [&](const auto& a, const auto& b) { return major(a) < major(b); });
  std::size_t begin = 0;
  while (begin < pts.size()) {
    std::size_t end = begin + 1;
    while (end < pts.size() && major(pts[end]) - major(pts[begin]) <= tol) ++end;
    std::sort(pts.begin() + begin, pts.begin() + end,
              [&](const auto& a, const auto& b) { return minor(a) < minor(b); });
    begin = end;
  }
}
}  // namespace

void sort_points(std::vector<cv::Point2d>& pts, const std::string& order, double row_tolerance) {
  if (order == "rows") return sort_grouped(pts, true, row_tolerance);
  if (order == "columns") return sort_grouped(pts, false, row_tolerance);
  if (order == "u") return std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) { return a.x < b.x; });
  if (order == "v") return std::sort(pts.begin(), pts.end(), [](const auto& a, const auto& b) { return a.y < b.y; });
  throw ConfigError("order", "order must be rows, columns, u or v, got '" + order + "'");
}

const SettingsSpec<InitialPointSettings>& InitialPointSettings::spec() {
  using S = InitialPointSettings;
  static const auto spec = [] {
    SettingsSpec<S> s;
    s.field("initial_points", &S::initial_points)
        .unit("px")
        .doc("initial points [[u, v], ...]; when absent, the dots found in the first frame, sorted by `order`");
    s.field("count", &S::count)
        .at_least(1)
        .doc("expected number of points; init fails with a reason when the first frame shows another number");
    s.field("order", &S::order)
        .def("rows")
        .one_of({"rows", "columns", "u", "v"})
        .doc(
            "order of dots found in the first frame: rows = top to bottom then left to right (reading order), "
            "columns = left to right then top to bottom, u or v = by that coordinate only");
    s.field("keep", &S::keep)
        .def("all")
        .one_of({"all", "roundest"})
        .doc(
            "which dots found in the first frame start (no initial_points): all = every one (count, when "
            "given, must match), roundest = the `count` closest to a disc, so that specks of texture and "
            "streaks found with the markers are left out at any camera roll");
    s.field("row_tolerance", &S::row_tolerance)
        .def(20.0)
        .at_least(0)
        .unit("px")
        .doc("dots whose v (u for columns) differ by at most this form one row (column) when sorting");
    s.alias("initial", "initial_points");
    return s;
  }();
  return spec;
}

const SettingsSpec<BlobSettings>& BlobSettings::spec() {
  using S = BlobSettings;
  static const auto spec = [] {
    SettingsSpec<S> s;
    s.field("polarity", &S::polarity)
        .def("dark")
        .one_of({"dark", "bright", "color"})
        .doc("what a marker dot looks like: darker or brighter than `threshold`, or close to `color`");
    s.field("threshold", &S::threshold)
        .def(70)
        .range(0, 255)
        .unit("grey level")
        .doc("dark: dot pixels are below it; bright: above it");
    s.field("color", &S::color)
        .def(Doubles{0, 0, 255})
        .size(3)
        .range(0, 255)
        .unit("BGR")
        .doc("colour of the dots when polarity = color");
    s.field("color_tolerance", &S::color_tolerance)
        .def(60.0)
        .above(0)
        .unit("BGR distance")
        .doc("a pixel within this distance of `color` belongs to a dot (polarity = color)");
    s.field("min_area", &S::min_area).def(5).at_least(1).unit("px").doc("smallest dot area; smaller blobs are noise");
    s.field("max_area", &S::max_area)
        .def(2000)
        .at_least(1)
        .unit("px")
        .doc("largest dot area; larger dark regions (shadows, grippers) are not dots");
    return s;
  }();
  return spec;
}

int expected_point_count(const InitialPointSettings& s) {
  if (s.initial_points) return static_cast<int>(s.initial_points->size());
  if (s.count) return *s.count;
  return -1;
}

BlobOptions BlobSettings::options() const {
  BlobOptions o;
  o.polarity = BlobOptions::parse_polarity(polarity);
  o.threshold = threshold;
  if (color.size() != 3) throw ConfigError("color", "color must have 3 entries (B, G, R)");
  o.color = cv::Vec3d(color[0], color[1], color[2]);
  o.color_tolerance = color_tolerance;
  o.min_area = min_area;
  o.max_area = max_area;
  if (o.max_area < o.min_area) throw ConfigError("max_area", "max_area must be >= min_area");
  return o;
}

std::vector<cv::Point2d> initial_points(const InitialPointSettings& s, const BlobSettings& blobs, const cv::Mat& image,
                                        BlobDetector& detector, const std::string& who) {
  std::vector<cv::Point2d> pts;
  if (s.initial_points) {
    for (const auto& row : *s.initial_points) {
      if (row.size() != 2) throw ConfigError("initial_points", who + ": each initial point is [u, v]");
      pts.emplace_back(row[0], row[1]);
    }
    if (pts.empty()) throw ConfigError("initial_points", who + ": initial_points is empty");
    if (s.count && *s.count != static_cast<int>(pts.size()))
      throw ConfigError("initial_points", who + ": initial_points has " + std::to_string(pts.size()) +
                                              " points, count says " + std::to_string(*s.count));
    return pts;
  }
  if (image.empty()) throw Error(who + ": needs a camera frame to find its initial points, or `initial_points`");
  std::vector<Blob> found;
  found.reserve(512);
  detector.reserve(image.cols, image.rows, 512);
  detector.detect(image, {}, found);
  if (s.keep == "roundest") {
    if (!s.count) throw ConfigError("keep", who + ": keep = \"roundest\" needs `count`, the number of markers");
    std::stable_sort(found.begin(), found.end(),
                     [](const Blob& a, const Blob& b) { return a.elongation < b.elongation; });
    if (static_cast<int>(found.size()) > *s.count) found.resize(static_cast<std::size_t>(*s.count));
  }
  for (const auto& b : found) pts.emplace_back(b.u, b.v);
  if (pts.empty())
    throw Error(who + ": found no markers in the first frame (polarity " + blobs.polarity + ", threshold " +
                std::to_string(blobs.threshold) + ")");
  if (s.count && *s.count != static_cast<int>(pts.size()))
    throw Error(who + ": found " + std::to_string(pts.size()) + " markers, expected " + std::to_string(*s.count));
  sort_points(pts, s.order, s.row_tolerance);
  return pts;
}

}  // namespace softservo::trackers
