// blob_detector.hpp — finds small dark, bright or coloured dots in an image.
//
// Shared by the `markers` tracker (every frame) and `lucas_kanade` (initial
// points and re-seeding). It labels the thresholded image itself, with
// buffers sized once by reserve(), so detect() does not allocate in the loop
// (cv::connectedComponentsWithStats would).
#pragma once

#include <opencv2/core.hpp>

#include <string>
#include <utility>
#include <vector>

namespace softservo::trackers {

struct BlobOptions {
  enum class Polarity { Dark, Bright, Color };
  Polarity polarity = Polarity::Dark;
  // Dark: a pixel belongs to a dot when its grey level is below `threshold`;
  // bright: above it. Colour: when its BGR distance to `color` is below
  // `color_tolerance`.
  int threshold = 70;
  cv::Vec3d color{0, 0, 255};
  double color_tolerance = 60;
  int min_area = 5;         // px, smaller blobs are noise
  int max_area = 2000;      // px, larger blobs are shadows, background, hands
  double min_fill = 0.4;    // area / bounding-box area: rejects thin streaks
  double max_aspect = 4.0;  // longer side / shorter side of the bounding box
  // A blob with a pixel closer than this to the image edge is cut by it: its
  // centroid would be biased inwards, so it is not reported at all.
  int border = 2;

  static Polarity parse_polarity(const std::string& s);
};

struct Blob {
  double u = 0, v = 0;  // response-weighted centroid, px (pixel centres at integers)
  int area = 0;         // px
  // √(λmax / λmin) of the pixels' second moments: 1 for a disc, larger for
  // an ellipse or a streak; unchanged by the camera's roll.
  double elongation = 1.0;
};

class BlobDetector {
 public:
  explicit BlobDetector(BlobOptions opt = {}) : opt_(std::move(opt)) {}

  // Sizes the buffers for images of this size and at most max_blobs results.
  void reserve(int width, int height, int max_blobs = 512);

  // Appends to `out` (cleared first) the blobs whose pixels lie in `roi`
  // (clipped to the image; an empty rect means the whole image). `image` is
  // 8-bit grey or BGR. Does not allocate after reserve() for that size,
  // provided out.capacity() >= max_blobs (reserve() of this class does not
  // touch `out`; callers reserve it once). Returns the number found.
  // With append, earlier results in `out` are kept and the count returned
  // is the new size.
  int detect(const cv::Mat& image, cv::Rect roi, std::vector<Blob>& out, bool append = false);

  const BlobOptions& options() const { return opt_; }

 private:
  float response(const cv::Mat& image, int x, int y) const;
  void refine_centroid(const cv::Mat& image, cv::Rect box, Blob& b) const;

  BlobOptions opt_;
  int width_ = 0, height_ = 0, max_blobs_ = 0;
  cv::Mat resp_;            // CV_32F, > 0 inside a dot
  cv::Mat visited_;         // CV_8U
  std::vector<int> stack_;  // flood-fill stack of pixel indices
};

}  // namespace softservo::trackers
