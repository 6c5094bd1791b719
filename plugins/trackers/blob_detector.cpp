#include "blob_detector.hpp"

#include "softservo/error.hpp"

#include <algorithm>
#include <cmath>

namespace softservo::trackers {

BlobOptions::Polarity BlobOptions::parse_polarity(const std::string& s) {
  if (s == "dark") return Polarity::Dark;
  if (s == "bright") return Polarity::Bright;
  if (s == "color") return Polarity::Color;
  throw ConfigError("polarity", "polarity must be dark, bright or color, got '" + s + "'");
}

void BlobDetector::reserve(int width, int height, int max_blobs) {
  if (width == width_ && height == height_ && max_blobs <= max_blobs_) return;
  width_ = width;
  height_ = height;
  max_blobs_ = max_blobs;
  resp_.create(height, width, CV_32F);
  visited_.create(height, width, CV_8U);
  stack_.assign(static_cast<std::size_t>(width) * height, 0);
}

float BlobDetector::response(const cv::Mat& image, int x, int y) const {
  if (image.channels() == 1) {
    const float g = image.ptr<std::uint8_t>(y)[x];
    return opt_.polarity == BlobOptions::Polarity::Bright ? g - opt_.threshold : opt_.threshold - g;
  }
  const std::uint8_t* p = image.ptr<std::uint8_t>(y) + 3 * x;
  if (opt_.polarity == BlobOptions::Polarity::Color) {
    const double db = p[0] - opt_.color[0], dg = p[1] - opt_.color[1], dr = p[2] - opt_.color[2];
    return static_cast<float>(opt_.color_tolerance - std::sqrt(db * db + dg * dg + dr * dr));
  }
  // Same weights as cv::cvtColor(BGR2GRAY).
  const float g = 0.114f * p[0] + 0.587f * p[1] + 0.299f * p[2];
  return opt_.polarity == BlobOptions::Polarity::Bright ? g - opt_.threshold : opt_.threshold - g;
}

// The thresholded centroid above weighs the dot's rim by how far each rim
// pixel is below the threshold, which depends on the texture behind it: a
// bias of ~0.1 px on textured backgrounds. This estimates the background
// response under the dot as a plane fitted to a ring around its bounding
// box, turns each pixel into a coverage c = (r − r_bg)/(r_peak − r_bg), and
// takes the coverage-weighted centroid over the box grown by one pixel
// (coverages below 0.1 are texture, not dot: they are cut off).
void BlobDetector::refine_centroid(const cv::Mat& image, cv::Rect box, Blob& b) const {
  const cv::Rect full(0, 0, image.cols, image.rows);
  const cv::Rect inner = cv::Rect(box.x - 1, box.y - 1, box.width + 2, box.height + 2) & full;
  const cv::Rect outer = cv::Rect(box.x - 3, box.y - 3, box.width + 6, box.height + 6) & full;
  const double cx = b.u, cy = b.v;
  // Least-squares plane r = a + p (x − cx) + q (y − cy) on the ring.
  double S[3][3] = {{0}}, R[3] = {0};
  for (int y = outer.y; y < outer.br().y; ++y)
    for (int x = outer.x; x < outer.br().x; ++x) {
      if (x >= inner.x - 1 && x <= inner.br().x && y >= inner.y - 1 && y <= inner.br().y) continue;
      const double f[3] = {1.0, x - cx, y - cy};
      const double r = response(image, x, y);
      for (int i = 0; i < 3; ++i) {
        R[i] += f[i] * r;
        for (int j = 0; j < 3; ++j) S[i][j] += f[i] * f[j];
      }
    }
  const double det = S[0][0] * (S[1][1] * S[2][2] - S[1][2] * S[2][1]) -
                     S[0][1] * (S[1][0] * S[2][2] - S[1][2] * S[2][0]) +
                     S[0][2] * (S[1][0] * S[2][1] - S[1][1] * S[2][0]);
  if (!(std::abs(det) > 1e-9)) return;  // no ring (image edge): keep the thresholded centroid
  auto solve = [&](int col) {
    double M[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) M[i][j] = j == col ? R[i] : S[i][j];
    return (M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) - M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
            M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0])) /
           det;
  };
  const double a = solve(0), p = solve(1), q = solve(2);
  double peak = -1e300;
  for (int y = box.y; y < box.br().y; ++y)
    for (int x = box.x; x < box.br().x; ++x) peak = std::max(peak, static_cast<double>(response(image, x, y)));
  double m0 = 0, mu = 0, mv = 0;
  for (int y = inner.y; y < inner.br().y; ++y)
    for (int x = inner.x; x < inner.br().x; ++x) {
      const double bg = a + p * (x - cx) + q * (y - cy);
      if (!(peak - bg > 1e-6)) return;
      double c = (response(image, x, y) - bg) / (peak - bg);
      c = std::clamp((c - 0.1) / 0.9, 0.0, 1.0);
      m0 += c, mu += c * x, mv += c * y;
    }
  if (m0 > 0) b.u = mu / m0, b.v = mv / m0;
}

int BlobDetector::detect(const cv::Mat& image, cv::Rect roi, std::vector<Blob>& out, bool append) {
  if (!append) out.clear();
  if (image.empty()) return 0;
  reserve(image.cols, image.rows, max_blobs_ > 0 ? max_blobs_ : 512);
  const cv::Rect full(0, 0, image.cols, image.rows);
  roi = roi.area() > 0 ? (roi & full) : full;
  if (roi.area() <= 0) return 0;

  visited_(roi).setTo(0);
  if (image.channels() == 1 && opt_.polarity != BlobOptions::Polarity::Color) {
    // Grey: one vectorised pass, r = ±(I − threshold).
    const bool bright = opt_.polarity == BlobOptions::Polarity::Bright;
    cv::Mat r = resp_(roi);
    image(roi).convertTo(r, CV_32F, bright ? 1.0 : -1.0, bright ? -opt_.threshold : opt_.threshold);
  } else {
    for (int y = roi.y; y < roi.br().y; ++y) {
      float* r = resp_.ptr<float>(y);
      for (int x = roi.x; x < roi.br().x; ++x) r[x] = response(image, x, y);
    }
  }

  const int W = image.cols, H = image.rows;
  for (int y = roi.y; y < roi.br().y; ++y) {
    for (int x = roi.x; x < roi.br().x; ++x) {
      if (visited_.at<std::uint8_t>(y, x) || resp_.at<float>(y, x) <= 0.f) continue;
      // Flood fill (4-connected) of one blob inside the ROI, accumulating
      // the response-weighted moments as it goes.
      std::size_t top = 0;
      stack_[top++] = y * W + x;
      visited_.at<std::uint8_t>(y, x) = 1;
      double m0 = 0, mu = 0, mv = 0;
      double su = 0, sv = 0, suu = 0, svv = 0, suv = 0;  // unweighted, about the seed pixel: the shape
      int area = 0, x0 = x, x1 = x, y0 = y, y1 = y;
      while (top > 0) {
        const int idx = stack_[--top];
        const int px = idx % W, py = idx / W;
        const double w = resp_.at<float>(py, px);
        m0 += w;
        mu += w * px;
        mv += w * py;
        ++area;
        const double du = px - x, dv = py - y;
        su += du, sv += dv, suu += du * du, svv += dv * dv, suv += du * dv;
        x0 = std::min(x0, px), x1 = std::max(x1, px);
        y0 = std::min(y0, py), y1 = std::max(y1, py);
        const int nx[4] = {px - 1, px + 1, px, px};
        const int ny[4] = {py, py, py - 1, py + 1};
        for (int j = 0; j < 4; ++j) {
          if (!roi.contains(cv::Point(nx[j], ny[j]))) continue;
          std::uint8_t& vis = visited_.at<std::uint8_t>(ny[j], nx[j]);
          if (vis || resp_.at<float>(ny[j], nx[j]) <= 0.f) continue;
          vis = 1;
          stack_[top++] = ny[j] * W + nx[j];
        }
      }
      const int bw = x1 - x0 + 1, bh = y1 - y0 + 1;
      if (area < opt_.min_area || area > opt_.max_area) continue;
      if (area < opt_.min_fill * bw * bh) continue;
      if (std::max(bw, bh) > opt_.max_aspect * std::min(bw, bh)) continue;
      if (x0 < opt_.border || y0 < opt_.border || x1 > W - 1 - opt_.border || y1 > H - 1 - opt_.border) continue;
      // A blob cut by the ROI edge is incomplete: its centroid is biased.
      const bool cut = (x0 == roi.x && roi.x > 0) || (y0 == roi.y && roi.y > 0) ||
                       (x1 == roi.br().x - 1 && roi.br().x < W) || (y1 == roi.br().y - 1 && roi.br().y < H);
      if (cut) continue;
      if (static_cast<int>(out.size()) >= max_blobs_) return static_cast<int>(out.size());
      Blob b{mu / m0, mv / m0, area};
      {  // elongation: √(λmax / λmin) of the pixels' covariance; 1 for a disc, whatever the roll
        const double a = area, cu = su / a, cv = sv / a;
        const double cuu = suu / a - cu * cu + 1.0 / 12, cvv = svv / a - cv * cv + 1.0 / 12, cuv = suv / a - cu * cv;
        const double mean = 0.5 * (cuu + cvv), dev = std::sqrt(0.25 * (cuu - cvv) * (cuu - cvv) + cuv * cuv);
        b.elongation = std::sqrt((mean + dev) / std::max(mean - dev, 1e-12));
      }
      refine_centroid(image, cv::Rect(x0, y0, bw, bh), b);
      out.push_back(b);
    }
  }
  return static_cast<int>(out.size());
}

}  // namespace softservo::trackers
