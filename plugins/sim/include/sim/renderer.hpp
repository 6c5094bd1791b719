// sim/renderer.hpp — a small z-buffered software rasteriser that turns the
// scene into the 8-bit image a webcam would give.
//
// What is drawn:
//   * the visible boundary of the deformed body, each boundary quad as two
//     triangles, perspective-correct textured with a procedural "sponge"
//     texture (bright foam with darker pores: plenty of corners for
//     Lucas–Kanade) fixed to the material (it deforms with the body), flat
//     Lambert-shaded with a fixed light;
//   * the markers as small dark discs painted on the material (they deform
//     and foreshorten with it and are hidden by whatever is in front);
//   * solid boxes (grippers, the clamping fixture), shaded grey (keep their
//     albedo >= 0.45: nothing but markers is darker than grey level 60);
//   * a static backdrop (a table seen from the camera), then optionally the
//     lens distortion (a remap precomputed once) and sensor noise.
// Rasterisation happens in the ideal pinhole image; a pixel (i, j) is sampled
// at its centre (u, v) = (i, j), the convention of cv::projectPoints.
//
// Cost (a render falls every ~8 control cycles at 30 fps): boxes that have
// not moved for a few frames (the clamping fixture; a gripper at rest) are
// drawn once into a cached layer (grey, material ids and depth over the
// backdrop); each frame restores only the rectangle the previous frame drew
// into, then draws the body and the moving boxes over it, with the same
// depth test. Rasterisation walks each row's span between the triangle's
// edges only. The result equals a full redraw except where two surfaces have
// exactly the same depth (tests/sim/test_render_reference.cpp bounds the
// difference to the plain rasteriser). With threads = 2 the frame is drawn
// as two bands of rows at once (sim/two_way_split.hpp), split where the
// body's image is halved; every pixel sees the same triangles in the same
// order, so the image is the same bits as on one thread.
//
// A frame may also be drawn in the background (start_render(), then
// finish_render() when its pixels are needed): what the drawing reads of the
// scene (node positions, boxes, hidden markers, the noise it draws) is taken
// when it starts, so the world may be stepped meanwhile and the image is
// still the one of the instant it was started: the same bits as render().
#pragma once

#include "sim/body.hpp"
#include "sim/camera_model.hpp"
#include "sim/two_way_split.hpp"

#include <opencv2/core/mat.hpp>

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <vector>

namespace softservo::sim {

// A solid box: centre pose in the world, half extents, grey albedo (0..1).
// A support (the table, the clamping fixture) is covered by the backdrop's
// cloth when the backdrop is plain (drawn in its colour, as backdrop).
struct SolidBox {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  Eigen::Vector3d half = Eigen::Vector3d::Constant(0.01);
  double albedo = 0.5;
  bool support = false;
};

// What is behind the object: the matte table of the default scene (mid
// grey, softly varying), or a plain cloth of one colour, the usual lab
// set-up for segmenting an object from its background (the `contour`
// tracker). Plain also covers the supports (SolidBox::support).
enum class Backdrop { Table, Plain };

struct RenderOptions {
  double texture_ppm = 4000.0;   // texels per metre of the body's surface
  double marker_radius = 0.002;  // m
  bool color = false;            // BGR (sponge yellow) instead of grey
  std::uint64_t seed = 1;        // texture and noise patterns
  // Draw resting boxes once into a cached layer and restore only what the
  // last frame drew (false: every frame redrawn whole, the plain reference).
  bool cache = true;
  // 1: draw on the calling thread; 2: two bands of rows at once, one on a
  // helper thread (the same image, about half the wall time).
  int threads = 2;
  Backdrop backdrop = Backdrop::Table;
  int backdrop_grey = 25;                          // plain backdrop, grey images
  std::array<int, 3> backdrop_color{150, 80, 35};  // plain backdrop, colour images (BGR: a blue cloth)
  // Draw the grippers (jaws, gripper bodies, flanges). false: an unoccluded
  // view of the object, for checking a vision path against the true outline.
  bool grippers = true;
};

class Renderer {
 public:
  Renderer(const ElasticBody& body, const PinholeCamera& camera, const RenderOptions& options);

  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;
  ~Renderer();  // finishes a frame still being drawn

  // Draws the scene into `out` (allocated on first use, then reused).
  // marker_hidden: one flag per marker (1 = do not draw it), may be empty.
  // rng drives the per-frame noise (vertex jitter noise_px, sensor noise).
  void render(const ElasticBody& body, const std::vector<SolidBox>& boxes,
              const std::vector<std::uint8_t>& marker_hidden, std::mt19937_64& rng, cv::Mat& out);

  // render() in two parts. start_render() takes the scene as it is now,
  // gives `out` its size and type and, with threads = 2, leaves the drawing
  // to the helper thread and returns; `out` must stay where it is until
  // finish_render() returns, which completes the pixels (helping with what
  // the helper has not begun). With one thread it draws at once. The next
  // start_render() (and set_camera_pose()) finishes the previous frame first.
  void start_render(const ElasticBody& body, const std::vector<SolidBox>& boxes,
                    const std::vector<std::uint8_t>& marker_hidden, std::mt19937_64& rng, cv::Mat& out);
  void finish_render();

  // A render() follows soon: wakes the helper thread of threads = 2 now (it
  // takes tens of µs to wake on an idle virtual core). No-op on one thread.
  void prepare() {
    if (split_) split_->prepare();
  }

  const PinholeCamera& camera() const { return camera_; }
  // A new pose for the same intrinsics (e.g. a camera-roll fault): the
  // cached layer of resting boxes is redrawn.
  void set_camera_pose(const PinholeCamera& c) {
    finish_render();
    camera_ = c;
    layer_valid_ = false;
  }
  const RenderOptions& options() const { return options_; }
  int width() const { return camera_.config().width; }
  int height() const { return camera_.config().height; }

 private:
  struct Vertex {
    Eigen::Vector2d p;  // ideal pixel
    double z;           // camera depth
    double ta, tb;      // texel coordinates (sponge) or unused
  };
  // Images a triangle is drawn into, and the rectangle drawn into so far.
  struct Layers {
    cv::Mat grey, material;  // CV_8U (material: 0 backdrop, 1 body, 2 solid)
    cv::Mat depth;           // CV_32F
    cv::Rect touched;        // empty: nothing drawn
  };
  // The rows [y0, y1) one thread draws, and the rectangle it drew into.
  struct Band {
    int y0 = 0, y1 = 0;
    cv::Rect touched;
  };
  // One frame's drawing, shared by the two bands. The scene it draws is the
  // renderer's copy (node_*, boxes_, hidden_), taken by start_render().
  struct FrameJob {
    Renderer* self = nullptr;
    const ElasticBody* body = nullptr;  // its mesh (constant) only
    cv::Rect restore;                   // what the previous frame drew
    cv::Mat* out = nullptr;             // grey output written per band, or nullptr (distortion / colour follow)
    int noise_row = -1;                 // first row of the noise window, or -1
  };
  struct FaceTexture {
    cv::Mat albedo;        // CV_8U
    cv::Mat marker_alpha;  // CV_8U, coverage 0..255
    cv::Mat marker_id;     // CV_8U, marker index or 255
    cv::Mat marker_near;   // CV_8U, 1 within two texels of a marker (skip the alpha lookup elsewhere)
  };
  void build_textures(const ElasticBody& body);
  // face >= 0: the body (textured); else a solid of grey albedo·shade,
  // written as `solid_material` (2, or 0 for a support under a plain backdrop).
  void draw_triangle(Layers& into, Band& band, const Vertex& v0, const Vertex& v1, const Vertex& v2, double shade,
                     int face, double albedo, const std::vector<std::uint8_t>& hidden, std::uint8_t solid_material = 2);
  // draw_triangle in two parts: what is computed once per triangle (nothing
  // when it is degenerate or outside the band), then the rows and pixels.
  struct Triangle;
  std::optional<Triangle> setup_triangle(const Band& band, const Vertex& v0, const Vertex& v1, const Vertex& v2) const;
  void fill_triangle(Layers& into, Triangle tri, double shade, int face, double albedo,
                     const std::vector<std::uint8_t>& hidden, std::uint8_t solid_material);
  void draw_body(Layers& into, Band& band, const ElasticBody& body, const std::vector<std::uint8_t>& hidden);
  // After the bands: lens distortion, sensor noise and colour into `out`
  // (a grey undistorted frame is finished inside the bands).
  void finish_image(cv::Mat& out);
  void draw_box(Layers& into, Band& band, const SolidBox& b, const std::vector<std::uint8_t>& hidden);
  // Restores, draws and (grey, undistorted) adds noise to one band's rows.
  void draw_band(const FrameJob& job, Band& band);
  static void draw_band_of(void* job, int half);
  // Where the bands meet: the row that halves the last frame's drawing work
  // (row_work_), or the body's image before there is one.
  int split_row() const;
  // Which boxes go into the cached layer (unchanged for kStillFrames frames);
  // redraws the layer when that set changes. Returns whether it did.
  bool update_box_layer(const std::vector<SolidBox>& boxes, const std::vector<std::uint8_t>& hidden);
  // Copies `r` of the cached layer into the work images.
  void restore(const cv::Rect& r);
  // dst = src + the noise bank's window from row r0, saturated, over rows
  // [y0, y1) (all rows by default); noise_row draws r0.
  void add_sensor_noise(const cv::Mat& src, int r0, cv::Mat& dst, int y0 = 0, int y1 = -1) const;
  static int noise_row(std::mt19937_64& rng);
  double lambert(const Eigen::Vector3d& n) const;

  static constexpr int kStillFrames = 3;

  PinholeCamera camera_;
  RenderOptions options_;
  std::vector<FaceTexture> tex_;  // per Face
  cv::Mat background_;            // CV_8U
  Layers layer_;                  // backdrop + resting boxes, drawn when they change
  Layers work_;                   // the frame being drawn (touched: what the next frame restores)
  Band bands_[2];
  // Per row, the drawing work of the last frame (pixels visited, a textured
  // one counted as kTexturedWork flat ones): frames change little, so it
  // predicts the next frame's balance.
  std::vector<int> row_work_;
  static constexpr int kTexturedWork = 4;
  std::unique_ptr<TwoWaySplit> split_;  // threads = 2
  bool layer_valid_ = false;
  std::vector<SolidBox> last_boxes_;    // the previous frame's boxes
  std::vector<int> still_frames_;       // per box: frames unchanged
  std::vector<std::uint8_t> in_layer_;  // per box: drawn into layer_
  cv::Mat map_x_, map_y_;               // distortion remap (empty if none)
  cv::Mat distorted_, noisy_;
  // Sensor noise, split by sign into two 8-bit banks (saturating SIMD adds):
  // W × (H + 97), a frame uses a random window of H rows.
  cv::Mat noise_add_, noise_sub_;
  // The scene of the frame being drawn, as start_render() found it.
  std::vector<Eigen::Vector2d> node_px_;
  std::vector<double> node_z_;
  std::vector<Eigen::Vector3d> node_pos_;  // world positions
  std::vector<SolidBox> boxes_;
  std::vector<std::uint8_t> hidden_;
  FrameJob job_;
  cv::Mat* out_ = nullptr;  // the frame being drawn, until finish_render()
  Eigen::Vector3d light_;
};

}  // namespace softservo::sim
