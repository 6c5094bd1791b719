#include "vision_support.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace vision_test {

softservo::Context context_for(const std::vector<softservo::ParamSpec>& specs,
                               const std::map<std::string, softservo::Value>& overrides) {
  softservo::Context ctx;
  for (const auto& s : specs)
    if (s.default_value()) ctx.params.set(s.name(), *s.default_value());
  for (const auto& [k, v] : overrides) ctx.params.set(k, v);
  ctx.instance = "tracker";
  return ctx;
}

cv::Mat random_texture(cv::Size size, std::uint64_t seed) {
  cv::RNG rng(seed);
  cv::Mat coarse(size.height / 6 + 2, size.width / 6 + 2, CV_32F), fine(size, CV_32F);
  rng.fill(coarse, cv::RNG::UNIFORM, 0.0, 1.0);
  rng.fill(fine, cv::RNG::UNIFORM, 0.0, 1.0);
  cv::GaussianBlur(coarse, coarse, cv::Size(0, 0), 1.0);
  cv::GaussianBlur(fine, fine, cv::Size(0, 0), 1.2);
  cv::Mat big;
  cv::resize(coarse, big, size, 0, 0, cv::INTER_CUBIC);
  cv::Mat t = 0.6 * big + 0.4 * fine;
  cv::normalize(t, t, 110, 210, cv::NORM_MINMAX);
  cv::Mat out;
  t.convertTo(out, CV_8U);
  return out;
}

void draw_dot(cv::Mat& grey, cv::Point2d c, double r, double level) {
  const int x0 = static_cast<int>(std::floor(c.x - r - 2)), x1 = static_cast<int>(std::ceil(c.x + r + 2));
  const int y0 = static_cast<int>(std::floor(c.y - r - 2)), y1 = static_cast<int>(std::ceil(c.y + r + 2));
  const int ss = 8;
  for (int y = std::max(y0, 0); y <= std::min(y1, grey.rows - 1); ++y)
    for (int x = std::max(x0, 0); x <= std::min(x1, grey.cols - 1); ++x) {
      int in = 0;
      for (int j = 0; j < ss; ++j)
        for (int i = 0; i < ss; ++i) {
          // Pixel (x, y) covers [x-0.5, x+0.5] × [y-0.5, y+0.5].
          const double qx = x - 0.5 + (i + 0.5) / ss - c.x, qy = y - 0.5 + (j + 0.5) / ss - c.y;
          in += qx * qx + qy * qy < r * r;
        }
      const double cov = in / double(ss * ss);
      auto& p = grey.at<std::uint8_t>(y, x);
      p = cv::saturate_cast<std::uint8_t>(p * (1 - cov) + level * cov);
    }
}

SyntheticSponge::SyntheticSponge(SpongeOptions o) : o_(o), rng_(o.seed) {
  // Object space is image space at rest, with a margin for the motion.
  const int margin = 200;
  cv::Mat tex = random_texture(cv::Size(o_.width + 2 * margin, o_.height + 2 * margin), o_.seed);
  // The sponge is a rectangle; the table around it is flat light grey.
  cv::Mat table(tex.size(), CV_8U, cv::Scalar(195));
  cv::Rect sponge(margin + 90, margin + 80, 460, 320);
  tex(sponge).copyTo(table(sponge));
  texture_ = table;
  object_pts_ = {{200, 160}, {320, 150}, {440, 170}, {260, 300}, {400, 310}};
  for (auto& p : object_pts_) p += cv::Point2d(margin, margin);
}

cv::Point2d SyntheticSponge::psi(int n, cv::Point2d u) const {
  const double tau = n / 300.0, two_pi = 2 * std::numbers::pi;
  const cv::Point2d c(o_.width / 2.0, o_.height / 2.0);
  const cv::Point2d T(o_.amplitude * std::sin(two_pi * tau) - o_.drift * n,
                      0.4 * o_.amplitude * std::sin(2 * two_pi * tau));
  const double th = 0.08 * std::sin(two_pi * tau * 1.3);
  const double a = o_.bend * std::sin(two_pi * tau * 1.5);
  const cv::Point2d d = u - c - T;
  const cv::Point2d r(std::cos(th) * d.x + std::sin(th) * d.y, -std::sin(th) * d.x + std::cos(th) * d.y);
  // The bend: x shifts with y and y with x (separable, smooth, |∇| < 0.15).
  const cv::Point2d e(a * std::sin(two_pi * u.y / 350 + 1.0), a * std::sin(two_pi * u.x / 450));
  return c + r + e + cv::Point2d(200, 200);
}

cv::Point2d SyntheticSponge::project(int n, cv::Point2d X) const {
  cv::Point2d u = X - cv::Point2d(200, 200);
  for (int it = 0; it < 30; ++it) {
    const cv::Point2d f = psi(n, u) - X;
    const double h = 1e-4;
    const cv::Point2d fx = (psi(n, u + cv::Point2d(h, 0)) - psi(n, u - cv::Point2d(h, 0))) / (2 * h);
    const cv::Point2d fy = (psi(n, u + cv::Point2d(0, h)) - psi(n, u - cv::Point2d(0, h))) / (2 * h);
    const double det = fx.x * fy.y - fy.x * fx.y;
    const cv::Point2d step((fy.y * f.x - fy.x * f.y) / det, (-fx.y * f.x + fx.x * f.y) / det);
    u -= step;
    if (step.dot(step) < 1e-24) break;
  }
  return u;
}

void SyntheticSponge::render(int n, softservo::Frame& f, std::vector<cv::Point2d>& truth, std::vector<int>& drawn,
                             std::vector<cv::Point2d>* ideal) {
  mapx_.create(o_.height, o_.width, CV_32F);
  mapy_.create(o_.height, o_.width, CV_32F);
  // psi is affine plus a bend that is separable (x part from y, y part from
  // x): evaluate it per row and column, not per pixel.
  const cv::Point2d o = psi(n, {0, 0}), ex = psi(n, {1, 0}) - o, ey = psi(n, {0, 1}) - o;
  std::vector<cv::Point2d> row(o_.height), col(o_.width);
  // Remove the bend from the affine probes, then add it back exactly.
  const double two_pi = 2 * std::numbers::pi, a = o_.bend * std::sin(two_pi * n / 300.0 * 1.5);
  auto bend_x = [&](double y) { return a * std::sin(two_pi * y / 350 + 1.0); };
  auto bend_y = [&](double x) { return a * std::sin(two_pi * x / 450); };
  const cv::Point2d lin_ex = ex - cv::Point2d(0, bend_y(1) - bend_y(0)),
                    lin_ey = ey - cv::Point2d(bend_x(1) - bend_x(0), 0);
  const cv::Point2d lin_o = o - cv::Point2d(bend_x(0), bend_y(0));
  for (int y = 0; y < o_.height; ++y) row[y] = lin_o + y * lin_ey + cv::Point2d(bend_x(y), 0);
  for (int x = 0; x < o_.width; ++x) col[x] = x * lin_ex + cv::Point2d(0, bend_y(x));
  for (int y = 0; y < o_.height; ++y) {
    float* mx = mapx_.ptr<float>(y);
    float* my = mapy_.ptr<float>(y);
    for (int x = 0; x < o_.width; ++x) {
      mx[x] = static_cast<float>(row[y].x + col[x].x);
      my[x] = static_cast<float>(row[y].y + col[x].y);
    }
  }
  cv::remap(texture_, img_, mapx_, mapy_, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(195));
  const int k = markers();
  truth.assign(k, {});
  drawn.assign(k, 0);
  if (ideal) ideal->assign(k, {});
  for (int i = 0; i < k; ++i) {
    const cv::Point2d u = project(n, object_pts_[i]);
    const cv::Point2d jitter(rng_.gaussian(o_.noise_px), rng_.gaussian(o_.noise_px));
    truth[i] = u + jitter;
    if (ideal) (*ideal)[i] = u;
    const bool hidden = i == o_.occlude_marker && n >= o_.occlude_from && n < o_.occlude_from + o_.occlude_frames;
    const bool in_image =
        truth[i].x >= -0.5 && truth[i].y >= -0.5 && truth[i].x <= o_.width - 0.5 && truth[i].y <= o_.height - 0.5;
    // The dot is round in the image: the bend and rotation are gentle, and a
    // round dot's centroid is its centre exactly.
    if (!hidden) draw_dot(img_, truth[i], o_.dot_radius);
    drawn[i] = !hidden && in_image;
  }
  noise_.create(img_.size(), CV_16S);
  rng_.fill(noise_, cv::RNG::NORMAL, 0.0, o_.intensity_noise);
  cv::Mat noisy;
  img_.convertTo(noisy, CV_16S);
  noisy += noise_;
  if (o_.bgr) {
    cv::Mat g;
    noisy.convertTo(g, CV_8U);
    cv::cvtColor(g, f.image, cv::COLOR_GRAY2BGR);
  } else {
    noisy.convertTo(f.image, CV_8U);
  }
  f.t = n / 30.0;
  f.index = n;
}

double ErrorStats::median() const {
  if (errors.empty()) return 0;
  std::vector<double> e = errors;
  std::nth_element(e.begin(), e.begin() + e.size() / 2, e.end());
  return e[e.size() / 2];
}

double ErrorStats::max() const { return errors.empty() ? 0 : *std::max_element(errors.begin(), errors.end()); }

}  // namespace vision_test
