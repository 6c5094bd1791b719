// Software rasteriser: textured body, markers, boxes, backdrop, distortion, noise.
#include "sim/renderer.hpp"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <utility>

namespace softservo::sim {

namespace {

// An 8-bit texture of at least 2 × 2 texels as a pointer and a row step
// (no cv::Mat indirection in the per-pixel loop).
struct Texels {
  const std::uint8_t* data;
  std::size_t step;
  int cols, rows;
  explicit Texels(const cv::Mat& m) : data(m.ptr<std::uint8_t>(0)), step(m.step[0]), cols(m.cols), rows(m.rows) {}
  std::uint8_t at(int r, int c) const { return data[static_cast<std::size_t>(r) * step + c]; }
  // Bilinear lookup, clamped to the edges.
  double bilinear(double x, double y) const {
    x = std::clamp(x, 0.0, cols - 1.0);
    y = std::clamp(y, 0.0, rows - 1.0);
    const int x0 = std::min(static_cast<int>(x), cols - 2), y0 = std::min(static_cast<int>(y), rows - 2);
    const int x1 = x0 + 1;
    const double fx = x - x0, fy = y - y0;
    const std::uint8_t* r0 = data + static_cast<std::size_t>(y0) * step;
    const std::uint8_t* r1 = r0 + step;
    return (1 - fy) * ((1 - fx) * r0[x0] + fx * r0[x1]) + fy * ((1 - fx) * r1[x0] + fx * r1[x1]);
  }
};

// The nearest texel index, clamped: std::lround without the library call
// (for t >= 0, floor(t + 0.5); below 0 both clamp to 0).
inline int nearest_index(double t, int n) {
  return std::clamp(static_cast<int>(t + 0.5), 0, n - 1);  // NOLINT(bugprone-incorrect-roundings): see above
}

// The columns [lo, hi] of row y where an edge function w(x) = a x + k may be
// >= 0, widened by a pixel (the per-pixel test decides; this only skips the
// pixels surely outside).
// (The bound is clamped to the row in double before the cast: a nearly
// horizontal edge puts it far beyond int.)
inline void clip_span(double a, double k, int& lo, int& hi) {
  if (a > 0)
    lo = static_cast<int>(std::clamp(std::ceil(-k / a) - 1, double(lo), double(hi) + 1));
  else if (a < 0)
    hi = static_cast<int>(std::clamp(std::floor(-k / a) + 1, double(lo) - 1, double(hi)));
  else if (k < 0)
    hi = lo - 1;
}

// A value q that is affine in the pixel (x, y): q(x, y) = ax x + ay y + k,
// from its values q0, q1, q2 at the vertices through the barycentric
// weights w0 = a0 x + b0 y + c0, w1 = a1 x + b1 y + c1, w2 = 1 - w0 - w1.
// 1/z and the texel coordinates times 1/z are: one multiply-add each per
// pixel instead of the weighted sums, and few enough live values to stay in
// registers.
struct Affine {
  double ax, ay, k;
  Affine(double q0, double q1, double q2, double a0, double b0, double c0, double a1, double b1, double c1)
      : ax(a0 * (q0 - q2) + a1 * (q1 - q2)),
        ay(b0 * (q0 - q2) + b1 * (q1 - q2)),
        k(c0 * (q0 - q2) + c1 * (q1 - q2) + q2) {}
};

}  // namespace

Renderer::Renderer(const ElasticBody& body, const PinholeCamera& camera, const RenderOptions& options)
    : camera_(camera), options_(options), light_(Eigen::Vector3d(0.3, -0.5, 1.0).normalized()) {
  const int W = width(), H = height();
  build_textures(body);

  // Backdrop: a matte table, mid grey with a soft large-scale variation; or
  // a plain cloth (one grey level: its colour is put in by finish_image).
  if (options.backdrop == Backdrop::Plain) {
    background_.create(H, W, CV_8U);
    background_.setTo(cv::Scalar(std::clamp(options.backdrop_grey, 0, 255)));
  } else {
    std::mt19937_64 rng(options.seed * 7919 + 17);
    cv::Mat small(std::max(2, H / 40), std::max(2, W / 40), CV_32F);
    std::uniform_real_distribution<float> u(-1.f, 1.f);
    for (int r = 0; r < small.rows; ++r)
      for (int c = 0; c < small.cols; ++c) small.at<float>(r, c) = u(rng);
    cv::Mat big;
    cv::resize(small, big, cv::Size(W, H), 0, 0, cv::INTER_CUBIC);
    cv::GaussianBlur(big, big, cv::Size(0, 0), 12.0);
    background_.create(H, W, CV_8U);
    for (int r = 0; r < H; ++r)
      for (int c = 0; c < W; ++c)
        background_.at<std::uint8_t>(r, c) =
            cv::saturate_cast<std::uint8_t>(100.0 + 8.0 * big.at<float>(r, c) + 6.0 * (r - H / 2.0) / H);
  }
  // The layers are written whole here, not first at the first frame: the
  // first touch of their ~3.6 MB of fresh pages costs ~10 ms of page faults
  // (on a virtual machine), which belongs to construction, not to the first
  // control cycle. The first frame redraws them anyway.
  for (Layers* l : {&layer_, &work_}) {
    background_.copyTo(l->grey);
    l->material = cv::Mat::zeros(H, W, CV_8U);
    l->depth.create(H, W, CV_32F);
    l->depth.setTo(std::numeric_limits<float>::infinity());
  }
  last_boxes_.reserve(16);
  still_frames_.reserve(16);
  in_layer_.reserve(16);

  if (camera_.has_distortion()) {
    // For every distorted pixel, where it comes from in the ideal image.
    const auto& c = camera_.config();
    cv::Matx33d K(c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
    cv::Mat D(1, 5, CV_64F);
    for (int i = 0; i < 5; ++i) D.at<double>(i) = c.distortion[i];
    std::vector<cv::Point2f> px, und;
    px.reserve(static_cast<std::size_t>(W) * H);
    for (int r = 0; r < H; ++r)
      for (int col = 0; col < W; ++col) px.emplace_back(static_cast<float>(col), static_cast<float>(r));
    cv::undistortPoints(px, und, K, D, cv::noArray(), K,
                        cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50, 1e-6));
    map_x_.create(H, W, CV_32F);
    map_y_.create(H, W, CV_32F);
    for (int r = 0; r < H; ++r)
      for (int col = 0; col < W; ++col) {
        map_x_.at<float>(r, col) = und[static_cast<std::size_t>(r) * W + col].x;
        map_y_.at<float>(r, col) = und[static_cast<std::size_t>(r) * W + col].y;
      }
  }
  if (camera_.config().intensity_noise > 0) {
    std::mt19937_64 rng(options.seed * 104729 + 3);
    std::normal_distribution<double> n(0.0, camera_.config().intensity_noise);
    noise_add_.create(H + 97, W, CV_8U);
    noise_sub_.create(H + 97, W, CV_8U);
    std::uint8_t* add = noise_add_.ptr<std::uint8_t>(0);
    std::uint8_t* sub = noise_sub_.ptr<std::uint8_t>(0);
    for (std::size_t i = 0; i < noise_add_.total(); ++i) {
      // (beyond ±255 the saturation gives the same image)
      const long v = std::clamp(std::lround(n(rng)), -255L, 255L);
      add[i] = static_cast<std::uint8_t>(std::max(v, 0L));
      sub[i] = static_cast<std::uint8_t>(std::max(-v, 0L));
    }
  }
  node_px_.resize(static_cast<std::size_t>(body.node_count()));
  node_z_.resize(static_cast<std::size_t>(body.node_count()));
  node_pos_.resize(static_cast<std::size_t>(body.node_count()));
  boxes_.reserve(16);
  hidden_.reserve(static_cast<std::size_t>(body.marker_count()));
  row_work_.assign(static_cast<std::size_t>(H), 0);
  if (options_.threads >= 2) split_ = std::make_unique<TwoWaySplit>();
}

void Renderer::build_textures(const ElasticBody& body) {
  const auto& cfg = body.config();
  const double ppm = options_.texture_ppm;
  tex_.resize(kFaceCount);
  for (int f = 0; f < kFaceCount; ++f) {
    const Face face = static_cast<Face>(f);
    const auto ax = face_plane_axes(face);
    const int tw = std::max(2, static_cast<int>(std::ceil(cfg.size[ax[0]] * ppm)));
    const int th = std::max(2, static_cast<int>(std::ceil(cfg.size[ax[1]] * ppm)));
    std::mt19937_64 rng(options_.seed * 1000003 + static_cast<std::uint64_t>(f) * 7 + 1);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    // Foam: bright base with a soft variation, then pores.
    cv::Mat low(std::max(2, th / 24), std::max(2, tw / 24), CV_32F);
    for (int r = 0; r < low.rows; ++r)
      for (int c = 0; c < low.cols; ++c) low.at<float>(r, c) = static_cast<float>(u01(rng) * 2 - 1);
    cv::Mat lowbig;
    cv::resize(low, lowbig, cv::Size(tw, th), 0, 0, cv::INTER_CUBIC);
    cv::Mat a(th, tw, CV_8U);
    for (int r = 0; r < th; ++r)
      for (int c = 0; c < tw; ++c)
        a.at<std::uint8_t>(r, c) = cv::saturate_cast<std::uint8_t>(210.0 + 12.0 * lowbig.at<float>(r, c));
    const double area_mm2 = cfg.size[ax[0]] * cfg.size[ax[1]] * 1e6;
    const int pores = static_cast<int>(area_mm2 * 0.35);
    const double tpmm = ppm / 1000.0;  // texels per mm
    for (int p = 0; p < pores; ++p) {
      const double cx = u01(rng) * tw, cy = u01(rng) * th;
      const double rad = (0.3 + 0.8 * u01(rng)) * tpmm;
      const int level = 125 + static_cast<int>(55 * u01(rng));
      cv::circle(a, cv::Point(static_cast<int>(cx * 16), static_cast<int>(cy * 16)),
                 std::max(1, static_cast<int>(rad * 16)), cv::Scalar(level), cv::FILLED, cv::LINE_AA, 4);
    }
    cv::GaussianBlur(a, a, cv::Size(0, 0), 0.6);
    tex_[f].albedo = a;
    tex_[f].marker_alpha = cv::Mat::zeros(th, tw, CV_8U);
    tex_[f].marker_id = cv::Mat(th, tw, CV_8U, cv::Scalar(255));
  }
  // Markers: discs with an analytic one-texel soft edge.
  const double rad = options_.marker_radius * ppm;
  for (int i = 0; i < body.marker_count(); ++i) {
    const Marker& m = body.marker(i);
    const auto ax = face_plane_axes(m.face);
    const double mx = (m.rest[ax[0]] - cfg.origin[ax[0]]) * ppm - 0.5;
    const double my = (m.rest[ax[1]] - cfg.origin[ax[1]]) * ppm - 0.5;
    auto& t = tex_[static_cast<int>(m.face)];
    const int r0 = std::max(0, static_cast<int>(my - rad - 2)),
              r1 = std::min(t.marker_alpha.rows - 1, static_cast<int>(my + rad + 2));
    const int c0 = std::max(0, static_cast<int>(mx - rad - 2)),
              c1 = std::min(t.marker_alpha.cols - 1, static_cast<int>(mx + rad + 2));
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c) {
        const double d = std::hypot(c - mx, r - my);
        const double cov = std::clamp(rad - d + 0.5, 0.0, 1.0);
        if (cov <= 0) continue;
        auto& al = t.marker_alpha.at<std::uint8_t>(r, c);
        const auto v = static_cast<std::uint8_t>(std::lround(cov * 255));
        if (v > al) {
          al = v;
          t.marker_id.at<std::uint8_t>(r, c) = static_cast<std::uint8_t>(std::min(i, 254));
        }
      }
  }
  for (auto& t : tex_) {
    cv::Mat any = t.marker_alpha > 0;
    cv::dilate(any, t.marker_near, cv::Mat::ones(5, 5, CV_8U));
  }
}

double Renderer::lambert(const Eigen::Vector3d& n) const { return 0.55 + 0.45 * std::max(0.0, n.dot(light_)); }

// What the rasteriser's loop reads of one triangle, set up once per
// triangle: its clipped bounding box, the edge functions and the affine
// forms of 1/z and the texel coordinates (see draw_triangle).
struct Renderer::Triangle {
  int x0, x1, y0, y1;             // bounding box within the band, inclusive
  double a0, b0, c0, a1, b1, c1;  // w0 = a0 x + b0 y + c0, w1 likewise; w2 = 1 - w0 - w1
  Affine iz, ta, tb;              // 1/z, ta/z, tb/z
};

std::optional<Renderer::Triangle> Renderer::setup_triangle(const Band& band, const Vertex& v0, const Vertex& v1,
                                                           const Vertex& v2) const {
  const int W = width();
  const double area = (v1.p - v0.p).x() * (v2.p - v0.p).y() - (v1.p - v0.p).y() * (v2.p - v0.p).x();
  if (std::abs(area) < 1e-12) return std::nullopt;
  const double minx = std::min({v0.p.x(), v1.p.x(), v2.p.x()}), maxx = std::max({v0.p.x(), v1.p.x(), v2.p.x()});
  const double miny = std::min({v0.p.y(), v1.p.y(), v2.p.y()}), maxy = std::max({v0.p.y(), v1.p.y(), v2.p.y()});
  // (bounds tested in double first: a vertex far outside must not overflow int)
  if (maxx < 0 || maxy < band.y0 || minx > W - 1 || miny > band.y1 - 1) return std::nullopt;
  const int x0 = std::max(0, static_cast<int>(std::ceil(minx))),
            x1 = std::min(W - 1, static_cast<int>(std::floor(maxx)));
  const int y0 = std::max(band.y0, static_cast<int>(std::ceil(miny)));
  const int y1 = std::min(band.y1 - 1, static_cast<int>(std::floor(maxy)));
  if (x0 > x1 || y0 > y1) return std::nullopt;
  const double inv_area = 1.0 / area;
  const double iz0 = 1.0 / v0.z, iz1 = 1.0 / v1.z, iz2 = 1.0 / v2.z;
  // Edge functions w_i(x, y) = a_i x + b_i y + c_i (barycentric coordinates,
  // w2 = 1 - w0 - w1), stepped incrementally along each row's span.
  const double a0 = (v1.p.y() - v2.p.y()) * inv_area, b0 = (v2.p.x() - v1.p.x()) * inv_area;
  const double c0 = (v1.p.x() * v2.p.y() - v2.p.x() * v1.p.y()) * inv_area;
  const double a1 = (v2.p.y() - v0.p.y()) * inv_area, b1 = (v0.p.x() - v2.p.x()) * inv_area;
  const double c1 = (v2.p.x() * v0.p.y() - v0.p.x() * v2.p.y()) * inv_area;
  return Triangle{x0,
                  x1,
                  y0,
                  y1,
                  a0,
                  b0,
                  c0,
                  a1,
                  b1,
                  c1,
                  Affine(iz0, iz1, iz2, a0, b0, c0, a1, b1, c1),
                  Affine(iz0 * v0.ta, iz1 * v1.ta, iz2 * v2.ta, a0, b0, c0, a1, b1, c1),
                  Affine(iz0 * v0.tb, iz1 * v1.tb, iz2 * v2.tb, a0, b0, c0, a1, b1, c1)};
}

void Renderer::draw_triangle(Layers& into, Band& band, const Vertex& v0, const Vertex& v1, const Vertex& v2,
                             double shade, int face, double albedo, const std::vector<std::uint8_t>& hidden,
                             std::uint8_t solid_material) {
  const std::optional<Triangle> tri = setup_triangle(band, v0, v1, v2);
  if (!tri) return;
  band.touched |= cv::Rect(tri->x0, tri->y0, tri->x1 - tri->x0 + 1, tri->y1 - tri->y0 + 1);
  fill_triangle(into, *tri, shade, face, albedo, hidden, solid_material);
}

// The per-pixel loop. Every value it reads is a local copy (the triangle is
// taken by value): the 8-bit stores may alias anything reached through a
// reference or a member, which would reload it on every pixel.
void Renderer::fill_triangle(Layers& into, const Triangle tri, double shade, int face, double albedo,
                             const std::vector<std::uint8_t>& hidden, std::uint8_t solid_material) {
  const double a0 = tri.a0, b0 = tri.b0, c0 = tri.c0, a1 = tri.a1, b1 = tri.b1, c1 = tri.c1;
  const Affine IZ = tri.iz, TA = tri.ta, TB = tri.tb;
  const bool textured = face >= 0;
  const FaceTexture* tex = textured ? &tex_[face] : &tex_[0];
  const Texels albedo_tx(tex->albedo), alpha_tx(tex->marker_alpha), id_tx(tex->marker_id), near_tx(tex->marker_near);
  const std::uint8_t flat = cv::saturate_cast<std::uint8_t>(255.0 * albedo * shade);  // a solid's grey
  const int hidden_n = static_cast<int>(hidden.size());
  const std::uint8_t* hidden_flag = hidden.data();
  const double iz_x = IZ.ax, ta_x = TA.ax, tb_x = TB.ax;
  for (int y = tri.y0; y <= tri.y1; ++y) {
    const double k0 = b0 * y + c0, k1 = b1 * y + c1;
    int xs = tri.x0, xe = tri.x1;
    clip_span(a0, k0, xs, xe);
    clip_span(a1, k1, xs, xe);
    clip_span(-(a0 + a1), 1.0 - k0 - k1, xs, xe);
    if (xs > xe) continue;
    row_work_[y] += (textured ? kTexturedWork : 1) * (xe - xs + 1);
    float* zrow = into.depth.ptr<float>(y);
    std::uint8_t* grow = into.grey.ptr<std::uint8_t>(y);
    std::uint8_t* mrow = into.material.ptr<std::uint8_t>(y);
    const double iz_k = IZ.ay * y + IZ.k, ta_k = TA.ay * y + TA.k, tb_k = TB.ay * y + TB.k;
    double w0 = a0 * xs + k0, w1 = a1 * xs + k1;
    for (int x = xs; x <= xe; ++x, w0 += a0, w1 += a1) {
      const double w2 = 1.0 - w0 - w1;
      if (w0 < 0 || w1 < 0 || w2 < 0) continue;
      const double zd = 1.0 / (iz_x * x + iz_k);
      const float z = static_cast<float>(zd);
      if (z >= zrow[x]) continue;
      zrow[x] = z;
      if (!textured) {
        mrow[x] = solid_material;
        grow[x] = flat;
        continue;
      }
      const double ta = (ta_x * x + ta_k) * zd, tb = (tb_x * x + tb_k) * zd;
      double value = albedo_tx.bilinear(ta, tb);
      const int ia = nearest_index(ta, near_tx.cols), ib = nearest_index(tb, near_tx.rows);
      if (near_tx.at(ib, ia)) {
        const double alpha = alpha_tx.bilinear(ta, tb) / 255.0;
        const int id = id_tx.at(ib, ia);
        if (alpha > 0 && (id == 255 || id >= hidden_n || !hidden_flag[id])) value *= 1.0 - 0.9 * alpha;
      }
      mrow[x] = 1;
      grow[x] = cv::saturate_cast<std::uint8_t>(value * shade);
    }
  }
}

void Renderer::draw_body(Layers& into, Band& band, const ElasticBody& body, const std::vector<std::uint8_t>& hidden) {
  const auto& cc = camera_.config();
  const Eigen::Vector3d C = cc.position;
  // Body: every boundary quad facing the camera, as two triangles.
  const auto& cfg = body.config();
  const double ppm = options_.texture_ppm;
  for (const auto& q : body.mesh().boundary()) {
    const int f = static_cast<int>(q.face);
    const auto ax = face_plane_axes(q.face);
    Vertex v[4];
    bool front = true;
    for (int k = 0; k < 4; ++k) {
      const int n = q.nodes[k];
      if (!(node_z_[n] > 1e-6)) front = false;
      const Eigen::Vector3d& X = body.mesh().rest()[n];
      v[k] = {node_px_[n], node_z_[n], (X[ax[0]] - cfg.origin[ax[0]]) * ppm - 0.5,
              (X[ax[1]] - cfg.origin[ax[1]]) * ppm - 0.5};
    }
    if (!front) continue;  // crossing the camera plane: not drawn
    const int tri[2][3] = {{0, 1, 2}, {0, 2, 3}};
    for (const auto& t : tri) {
      const Eigen::Vector3d &P0 = node_pos_[q.nodes[t[0]]], &P1 = node_pos_[q.nodes[t[1]]],
                            &P2 = node_pos_[q.nodes[t[2]]];
      Eigen::Vector3d nrm = (P1 - P0).cross(P2 - P0);
      if (nrm.dot(C - P0) <= 0) continue;  // back face
      nrm.normalize();
      draw_triangle(into, band, v[t[0]], v[t[1]], v[t[2]], lambert(nrm), f, 0.0, hidden);
    }
  }
}

void Renderer::draw_box(Layers& into, Band& band, const SolidBox& b, const std::vector<std::uint8_t>& hidden) {
  static const int corner_faces[6][4] = {{0, 2, 6, 4}, {1, 5, 7, 3}, {0, 4, 5, 1},
                                         {2, 3, 7, 6}, {0, 1, 3, 2}, {4, 6, 7, 5}};
  const auto& cc = camera_.config();
  const Eigen::Vector3d C = cc.position;
  Eigen::Vector3d P[8];
  Vertex v[8];
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d local((k & 1 ? 1 : -1) * b.half.x(), (k & 2 ? 1 : -1) * b.half.y(),
                                (k & 4 ? 1 : -1) * b.half.z());
    P[k] = b.pose * local;
    const Eigen::Vector3d Xc = camera_.to_camera(P[k]);
    if (!(Xc.z() > 1e-6)) return;  // crossing the camera plane: not drawn
    v[k] = {{cc.fx * Xc.x() / Xc.z() + cc.cx, cc.fy * Xc.y() / Xc.z() + cc.cy}, Xc.z(), 0, 0};
  }
  // A support under a plain backdrop is covered by the cloth: its grey
  // level, unshaded, and backdrop in the material ids (coloured with it).
  const bool cloth = b.support && options_.backdrop == Backdrop::Plain;
  const double albedo = cloth ? std::clamp(options_.backdrop_grey, 0, 255) / 255.0 : b.albedo;
  const std::uint8_t material = cloth ? 0 : 2;
  for (const auto& fc : corner_faces) {
    Eigen::Vector3d nrm = (P[fc[1]] - P[fc[0]]).cross(P[fc[2]] - P[fc[0]]);
    if (nrm.dot(b.pose.translation() - P[fc[0]]) > 0) nrm = -nrm;  // make it outward
    if (nrm.dot(C - P[fc[0]]) <= 0) continue;
    nrm.normalize();
    const double s = cloth ? 1.0 : lambert(nrm);
    draw_triangle(into, band, v[fc[0]], v[fc[1]], v[fc[2]], s, -1, albedo, hidden, material);
    draw_triangle(into, band, v[fc[0]], v[fc[2]], v[fc[3]], s, -1, albedo, hidden, material);
  }
}

namespace {
bool same_box(const SolidBox& a, const SolidBox& b) {
  return a.pose.matrix() == b.pose.matrix() && a.half == b.half && a.albedo == b.albedo;
}
}  // namespace

bool Renderer::update_box_layer(const std::vector<SolidBox>& boxes, const std::vector<std::uint8_t>& hidden) {
  bool redraw = !layer_valid_;
  if (boxes.size() != last_boxes_.size()) {  // another scene: start counting again
    still_frames_.assign(boxes.size(), 0);
    in_layer_.assign(boxes.size(), 0);
    redraw = true;
  } else {
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      const bool still = same_box(boxes[i], last_boxes_[i]);
      still_frames_[i] = still ? still_frames_[i] + 1 : 0;
      const bool want = options_.cache && still_frames_[i] >= kStillFrames;
      if (want != static_cast<bool>(in_layer_[i])) redraw = true;  // moved away, or came to rest
    }
  }
  last_boxes_.assign(boxes.begin(), boxes.end());
  if (!redraw) return false;
  background_.copyTo(layer_.grey);
  std::fill(layer_.material.ptr<std::uint8_t>(0), layer_.material.ptr<std::uint8_t>(0) + layer_.material.total(),
            std::uint8_t{0});
  std::fill(layer_.depth.ptr<float>(0), layer_.depth.ptr<float>(0) + layer_.depth.total(),
            std::numeric_limits<float>::infinity());
  Band all{0, height(), {}};
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    in_layer_[i] = options_.cache && still_frames_[i] >= kStillFrames;
    if (in_layer_[i]) draw_box(layer_, all, boxes[i], hidden);
  }
  layer_valid_ = true;
  return true;
}

void Renderer::restore(const cv::Rect& r) {
  if (r.empty()) return;
  layer_.grey(r).copyTo(work_.grey(r));
  layer_.material(r).copyTo(work_.material(r));
  layer_.depth(r).copyTo(work_.depth(r));
}

int Renderer::noise_row(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> off(0, 96);
  return off(rng);
}

void Renderer::add_sensor_noise(const cv::Mat& src, int r0, cv::Mat& dst, int y0, int y1) const {
  if (y1 < 0) y1 = height();
  if (y0 >= y1) return;
  const cv::Range rows(y0, y1), noise_rows(r0 + y0, r0 + y1);
  cv::Mat d = dst.rowRange(rows);
  // clamp(src + n, 0, 255) for a signed n: add its positive part, subtract its negative part, both saturating.
  cv::add(src.rowRange(rows), noise_add_.rowRange(noise_rows), d);
  cv::subtract(d, noise_sub_.rowRange(noise_rows), d);
}

int Renderer::split_row() const {
  const int H = height();
  long total = 0;
  for (int w : row_work_) total += w;
  if (total > 0) {
    long below = 0;
    for (int y = 0; y < H; ++y)
      if ((below += row_work_[y]) * 2 >= total) return y + 1;
  }
  double lo = H, hi = 0;
  for (std::size_t n = 0; n < node_px_.size(); ++n)
    if (node_z_[n] > 1e-6) {
      lo = std::min(lo, node_px_[n].y());
      hi = std::max(hi, node_px_[n].y());
    }
  lo = std::max(lo, 0.0);
  hi = std::min(hi, H - 1.0);
  return lo < hi ? static_cast<int>(0.5 * (lo + hi)) : H / 2;
}

void Renderer::draw_band(const FrameJob& job, Band& band) {
  band.touched = cv::Rect();
  if (band.y0 >= band.y1) return;
  std::fill(row_work_.begin() + band.y0, row_work_.begin() + band.y1, 0);
  restore(job.restore & cv::Rect(0, band.y0, width(), band.y1 - band.y0));
  // The moving boxes first: the body's pixels behind a gripper jaw then fail
  // the depth test before they are textured.
  for (std::size_t i = 0; i < boxes_.size(); ++i)
    if (!in_layer_[i]) draw_box(work_, band, boxes_[i], hidden_);
  draw_body(work_, band, *job.body, hidden_);
  if (!job.out) return;
  if (job.noise_row >= 0)
    add_sensor_noise(work_.grey, job.noise_row, *job.out, band.y0, band.y1);
  else
    work_.grey.rowRange(band.y0, band.y1).copyTo(job.out->rowRange(band.y0, band.y1));
}

void Renderer::draw_band_of(void* job, int half) {
  const auto* j = static_cast<const FrameJob*>(job);
  j->self->draw_band(*j, j->self->bands_[half]);
}

Renderer::~Renderer() {
  try {
    finish_render();
  } catch (...) {  // a band's failure: nobody is left to see this frame
  }
}

void Renderer::render(const ElasticBody& body, const std::vector<SolidBox>& boxes,
                      const std::vector<std::uint8_t>& marker_hidden, std::mt19937_64& rng, cv::Mat& out) {
  start_render(body, boxes, marker_hidden, rng, out);
  finish_render();
}

void Renderer::start_render(const ElasticBody& body, const std::vector<SolidBox>& boxes,
                            const std::vector<std::uint8_t>& marker_hidden, std::mt19937_64& rng, cv::Mat& out) {
  finish_render();  // the previous frame: this one restores what it drew
  const int W = width(), H = height();
  const auto& cc = camera_.config();
  // Where the last frame drew: the work images go back to the cached layer there.
  if (update_box_layer(boxes, marker_hidden) || !options_.cache) work_.touched = cv::Rect(0, 0, W, H);

  // The scene as it is now: the nodes projected once (with optional
  // per-vertex jitter: noise_px), the boxes and the hidden markers copied.
  std::normal_distribution<double> jitter(0.0, 1.0);
  const bool jit = cc.noise_px > 0;
  for (int n = 0; n < body.node_count(); ++n) {
    node_pos_[n] = body.position(n);
    const Eigen::Vector3d Xc = camera_.to_camera(node_pos_[n]);
    node_z_[n] = Xc.z();
    node_px_[n] = {cc.fx * Xc.x() / Xc.z() + cc.cx, cc.fy * Xc.y() / Xc.z() + cc.cy};
    if (jit) node_px_[n] += cc.noise_px * Eigen::Vector2d(jitter(rng), jitter(rng));
  }
  boxes_ = boxes;
  hidden_ = marker_hidden;
  // (the noise window is drawn before the drawing: the drawing takes nothing from rng)
  const int r0 = noise_add_.empty() ? -1 : noise_row(rng);
  // A grey undistorted frame is finished inside the bands; otherwise the
  // distortion and the colour need the whole drawing first.
  const bool finish_in_bands = !options_.color && map_x_.empty();
  out.create(H, W, options_.color ? CV_8UC3 : CV_8UC1);
  job_ = FrameJob{this, &body, work_.touched, finish_in_bands ? &out : nullptr, r0};
  out_ = &out;
  if (split_) {
    const int ys = split_row();
    bands_[0] = {0, ys, {}};
    bands_[1] = {ys, H, {}};
    split_->post(&Renderer::draw_band_of, &job_);
  } else {
    bands_[0] = {0, H, {}};
    bands_[1] = {H, H, {}};
    draw_band(job_, bands_[0]);
  }
}

void Renderer::finish_render() {
  if (!out_) return;
  cv::Mat& out = *std::exchange(out_, nullptr);
  work_.touched = cv::Rect(0, 0, width(), height());  // if a band fails: the next frame restores everything
  if (split_) split_->wait();
  work_.touched = bands_[0].touched | bands_[1].touched;
  if (!job_.out) finish_image(out);
}

void Renderer::finish_image(cv::Mat& out) {
  const int W = width(), H = height();
  // Lens distortion, then sensor noise (into other images: work_ stays the
  // clean drawing the next frame restores from).
  const cv::Mat* src = &work_.grey;
  if (!map_x_.empty()) {
    cv::remap(work_.grey, distorted_, map_x_, map_y_, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
    src = &distorted_;
  }
  const int r0 = job_.noise_row;
  if (!options_.color) {
    if (r0 >= 0)
      add_sensor_noise(*src, r0, out);
    else
      src->copyTo(out);
    return;
  }
  if (r0 >= 0) {
    noisy_.create(H, W, CV_8UC1);
    add_sensor_noise(*src, r0, noisy_);
    src = &noisy_;
  }
  // Colour: tint the body yellow (a cleaning sponge), the rest stays
  // neutral; a plain backdrop takes its colour (plus the pixel's noise).
  const bool cloth = options_.backdrop == Backdrop::Plain;
  const int level = std::clamp(options_.backdrop_grey, 0, 255);
  for (int r = 0; r < H; ++r) {
    const std::uint8_t* g = src->ptr<std::uint8_t>(r);
    const std::uint8_t* m = work_.material.ptr<std::uint8_t>(r);  // ideal-image ids (close enough under distortion)
    cv::Vec3b* o = out.ptr<cv::Vec3b>(r);
    for (int c = 0; c < W; ++c) {
      if (m[c] == 1)
        o[c] = cv::Vec3b(static_cast<std::uint8_t>(g[c] * 0.45), static_cast<std::uint8_t>(g[c] * 0.9), g[c]);
      else if (cloth && m[c] == 0) {
        const int noise = g[c] - level;
        o[c] = cv::Vec3b(cv::saturate_cast<std::uint8_t>(options_.backdrop_color[0] + noise),
                         cv::saturate_cast<std::uint8_t>(options_.backdrop_color[1] + noise),
                         cv::saturate_cast<std::uint8_t>(options_.backdrop_color[2] + noise));
      } else
        o[c] = cv::Vec3b(g[c], g[c], g[c]);
    }
  }
}

}  // namespace softservo::sim
