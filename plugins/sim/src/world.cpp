// sim.elastic: parameters, construction, the per-cycle advance, rendering and projections.
#include "sim/world.hpp"

#include "settings_vectors.hpp"

#include <softservo/error.hpp>
#include <softservo/settings.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

namespace softservo::sim {

using detail::vec3;
using softservo::ConfigError;
using softservo::ParamSpec;

GraspDriver::~GraspDriver() = default;

namespace {
const softservo::Strings kFaces{"x-", "x+", "y-", "y+", "z-", "z+"};

}  // namespace

namespace {

// The parameters of sim.elastic, declared once; the dotted names are the
// sub-tables [world.object], [world.solver] and [world.camera].
struct ElasticSettings {
  softservo::Doubles object_size;
  softservo::Doubles object_origin;
  softservo::Ints object_cells;
  std::string object_element;
  double object_young_modulus;
  double object_poisson_ratio;
  double object_density;
  std::string object_clamped;
  double object_clamp_depth;
  softservo::Strings object_grasps;
  double object_grasp_depth;
  std::string object_marker_face;
  softservo::Rows object_markers;
  double object_marker_radius;
  double object_texture_ppm;
  softservo::Doubles gravity;
  bool table_enabled;
  double table_height;
  double table_stiffness;
  double solver_tolerance;
  int solver_max_iterations;
  std::string solver_tangent;
  int camera_width;
  int camera_height;
  double camera_fx;
  double camera_fy;
  double camera_cx;
  double camera_cy;
  softservo::Doubles camera_distortion;
  softservo::Doubles camera_position;
  softservo::Doubles camera_look_at;
  softservo::Doubles camera_up;
  double camera_roll_deg;
  double camera_noise_px;
  double camera_intensity_noise;
  double camera_fps;
  bool camera_color;
  std::string camera_backdrop;
  int camera_backdrop_grey;
  softservo::Doubles camera_backdrop_color;
  bool camera_draw_grippers;
  int camera_render_threads;
  bool log;

  static const softservo::SettingsSpec<ElasticSettings>& spec();
};

// The elastic block: its size, mesh, material, clamps, grasps and markers.
void declare_object(softservo::SettingsSpec<ElasticSettings>& s) {
  using S = ElasticSettings;
  const BodyConfig b;
  const RenderOptions r;
  softservo::Rows markers;
  for (const auto& m : default_markers()) markers.push_back({m.a, m.b});
  s.field("object.size", &S::object_size)
      .def(softservo::Doubles{b.size.x(), b.size.y(), b.size.z()})
      .size(3)
      .bounds(0, false, 10, true)
      .unit("m")
      .doc("block dimensions along x, y, z (a cleaning sponge by default)");
  s.field("object.origin", &S::object_origin)
      .def(softservo::Doubles{b.origin.x(), b.origin.y(), b.origin.z()})
      .size(3)
      .unit("m")
      .doc("world position of the block's minimum corner at rest");
  s.field("object.cells", &S::object_cells)
      .def(softservo::Ints{b.cells[0], b.cells[1], b.cells[2]})
      .size(3)
      .range(1, 200)
      .doc("mesh resolution: hexahedral cells along x, y, z (each split into 6 tetrahedra)");
  s.field("object.element", &S::object_element)
      .def("tet4")
      .one_of({"tet4", "tet10"})
      .doc(
          "finite element: tet4 (linear, 4 nodes) or tet10 (quadratic, 10 nodes: bends without locking on "
          "coarse meshes, about 7x the nodes of the same cells)");
  s.field("object.young_modulus", &S::object_young_modulus)
      .def(b.young_modulus)
      .above(0)
      .unit("Pa")
      .doc("Young's modulus E of the neo-Hookean material");
  s.field("object.poisson_ratio", &S::object_poisson_ratio)
      .def(b.poisson_ratio)
      .bounds(0, true, 0.49, true)
      .doc("Poisson's ratio ν of the material");
  s.field("object.density", &S::object_density)
      .def(b.density)
      .at_least(0)
      .unit("kg/m^3")
      .doc("mass density (loads the body with its weight under `gravity`)");
  s.field("object.clamped", &S::object_clamped)
      .def("x+")
      .one_of({"none", "x-", "x+", "y-", "y+", "z-", "z+"})
      .doc("face held fixed (resting against a fixture), or none");
  s.field("object.clamp_depth", &S::object_clamp_depth)
      .def(b.clamp_depth)
      .at_least(0)
      .unit("m")
      .doc("nodes within this distance of the clamped face are clamped too");
  s.field("object.grasps", &S::object_grasps)
      .def(softservo::Strings{"x-"})
      .one_of(grasp_region_names())
      .doc(
          "regions grasped by end effectors, one per entry, robots name theirs by index: a face (x-, x+, y-, "
          "y+, z-, z+) or an edge of two faces in axis order (x-y-, x-y+, ..., y+z+; a corner of a thin "
          "sheet)");
  s.field("object.grasp_depth", &S::object_grasp_depth)
      .def(b.grasp_depth)
      .at_least(0)
      .unit("m")
      .doc("nodes within this distance of a grasped face move rigidly with the gripper");
  s.field("object.marker_face", &S::object_marker_face).def("z+").one_of(kFaces).doc("face the markers are painted on");
  s.field("object.markers", &S::object_markers)
      .def(markers)
      .range(0, 1)
      .doc(
          "marker positions on marker_face, rows [a, b] as fractions of the face (x faces: y,z; y faces: "
          "x,z; z faces: x,y)");
  s.field("object.marker_radius", &S::object_marker_radius)
      .def(r.marker_radius)
      .bounds(0, false, 0.05, true)
      .unit("m")
      .doc("radius of the dark marker dots");
  s.field("object.texture_ppm", &S::object_texture_ppm)
      .def(r.texture_ppm)
      .range(200, 20000)
      .unit("1/m")
      .doc("texels per metre of the procedural sponge texture");
}

// Gravity and the table under the block.
void declare_scene(softservo::SettingsSpec<ElasticSettings>& s) {
  using S = ElasticSettings;
  const BodyConfig b;
  s.field("gravity", &S::gravity)
      .def(softservo::Doubles{b.gravity.x(), b.gravity.y(), b.gravity.z()})
      .size(3)
      .unit("m/s^2")
      .doc("gravitational acceleration");
  s.field("table.enabled", &S::table_enabled)
      .def(b.table.enabled)
      .doc(
          "a frictionless table plane z = table.height under the object (penalty contact in the "
          "quasi-static solve; drawn as a grey slab)");
  s.field("table.height", &S::table_height)
      .def(b.table.height)
      .range(-10, 10)
      .unit("m")
      .doc("world z of the table's top; the object should rest on or above it at rest");
  s.field("table.stiffness", &S::table_stiffness)
      .def(b.table.stiffness)
      .range(1, 1e6)
      .doc(
          "penalty spring per node in units of E*h (Young's modulus times the smallest cell edge): a node "
          "under a nodal force f sinks f / (stiffness E h) into the table");
}

// The quasi-static solver: its tolerance, iterations and tangent policy.
void declare_solver(softservo::SettingsSpec<ElasticSettings>& s) {
  using S = ElasticSettings;
  const BodyConfig b;
  s.field("solver.tolerance", &S::solver_tolerance)
      .def(b.solver.tolerance)
      .bounds(0, false, 1e-2, true)
      .doc("Newton stops when max |residual| <= tolerance * E * h^2 (h: smallest cell edge)");
  s.field("solver.max_iterations", &S::solver_max_iterations)
      .def(std::int64_t{b.solver.max_iterations})
      .range(1, 1000)
      .doc("Newton iterations per step before the step is a fault");
  s.field("solver.tangent", &S::solver_tangent)
      .def("adaptive")
      .one_of({"adaptive", "always"})
      .doc(
          "adaptive: reuse the factorised tangent while it converges fast (modified Newton); always: "
          "refactorise every iteration (plain Newton)");
}

// The camera: its intrinsics and pose.
void declare_camera(softservo::SettingsSpec<ElasticSettings>& s) {
  using S = ElasticSettings;
  const CameraConfig c;
  s.field("camera.width", &S::camera_width).def(std::int64_t{c.width}).range(16, 8192).unit("px").doc("image width");
  s.field("camera.height", &S::camera_height)
      .def(std::int64_t{c.height})
      .range(16, 8192)
      .unit("px")
      .doc("image height");
  s.field("camera.fx", &S::camera_fx).def(c.fx).above(0).unit("px").doc("focal length along u");
  s.field("camera.fy", &S::camera_fy).def(c.fy).above(0).unit("px").doc("focal length along v");
  s.field("camera.cx", &S::camera_cx).def(c.cx).range(-1e4, 1e4).unit("px").doc("principal point u");
  s.field("camera.cy", &S::camera_cy).def(c.cy).range(-1e4, 1e4).unit("px").doc("principal point v");
  s.field("camera.distortion", &S::camera_distortion)
      .def(softservo::Doubles{0, 0, 0, 0, 0})
      .size(5)
      .range(-10, 10)
      .doc("OpenCV distortion [k1, k2, p1, p2, k3]");
  s.field("camera.position", &S::camera_position)
      .def(softservo::Doubles{c.position.x(), c.position.y(), c.position.z()})
      .size(3)
      .unit("m")
      .doc("camera centre in the world");
  s.field("camera.look_at", &S::camera_look_at)
      .def(softservo::Doubles{c.look_at.x(), c.look_at.y(), c.look_at.z()})
      .size(3)
      .unit("m")
      .doc("point on the optical axis");
  s.field("camera.up", &S::camera_up)
      .def(softservo::Doubles{c.up.x(), c.up.y(), c.up.z()})
      .size(3)
      .doc("world direction that appears up in the image (before roll)");
  s.field("camera.roll_deg", &S::camera_roll_deg)
      .def(c.roll_deg)
      .range(-180, 180)
      .unit("deg")
      .doc("rotation of the camera about its optical axis");
}

// What the camera's images hold: noise, frame rate, colour, backdrop, the grippers.
void declare_camera_image(softservo::SettingsSpec<ElasticSettings>& s) {
  using S = ElasticSettings;
  const CameraConfig c;
  const RenderOptions r;
  s.field("camera.noise_px", &S::camera_noise_px)
      .def(c.noise_px)
      .range(0, 20)
      .unit("px")
      .doc("sigma of Gaussian noise on image positions (sim.truth points, rendered vertices)");
  s.field("camera.intensity_noise", &S::camera_intensity_noise)
      .def(c.intensity_noise)
      .range(0, 50)
      .unit("grey levels")
      .doc("sigma of Gaussian sensor noise added to rendered images");
  s.field("camera.fps", &S::camera_fps)
      .def(c.fps)
      .bounds(0, false, 10000, true)
      .unit("Hz")
      .doc("frame rate of sim.camera; between frames the last one is held");
  s.field("camera.color", &S::camera_color).def(false).doc("render BGR (a yellow sponge) instead of grey");
  s.field("camera.backdrop", &S::camera_backdrop)
      .def("table")
      .one_of({"table", "plain"})
      .doc(
          "what is behind the object: table (a softly varying mid-grey table) or plain (a cloth of one "
          "colour, backdrop_grey / backdrop_color, which also covers the table and the clamping fixture: "
          "a lab's set-up for segmenting the object's outline)");
  s.field("camera.backdrop_grey", &S::camera_backdrop_grey)
      .def(std::int64_t{r.backdrop_grey})
      .range(0, 255)
      .unit("grey level")
      .doc("the plain backdrop's grey level in grey images (the default contrasts with the bright sponge)");
  s.field("camera.backdrop_color", &S::camera_backdrop_color)
      .def(softservo::Doubles{double(r.backdrop_color[0]), double(r.backdrop_color[1]), double(r.backdrop_color[2])})
      .size(3)
      .range(0, 255)
      .doc(
          "the plain backdrop's colour [B, G, R] in colour images (the default: a blue cloth, against "
          "the yellow sponge and the grey grippers)");
  s.field("camera.draw_grippers", &S::camera_draw_grippers)
      .def(true)
      .doc(
          "draw the grippers (jaws, gripper bodies, flanges); false shows the object unoccluded (for "
          "checking a vision path against the true outline)");
  s.field("camera.render_threads", &S::camera_render_threads)
      .def(std::int64_t{r.threads})
      .range(1, 2)
      .doc(
          "threads a render uses: 2 draws on a helper thread too (two bands of rows at once, or, in a host "
          "run, the whole frame while the loop steps on; the same image), 1 keeps it on the loop's thread");
  s.field("log", &S::log)
      .def(false)
      .doc("add per-cycle log columns: Newton iterations, residual, displacement summary, grasp forces");
}

const softservo::SettingsSpec<ElasticSettings>& ElasticSettings::spec() {
  static const auto spec = [] {
    softservo::SettingsSpec<ElasticSettings> s;
    declare_object(s);
    declare_scene(s);
    declare_solver(s);
    declare_camera(s);
    declare_camera_image(s);
    return s;
  }();
  return spec;
}

WorldConfig config_from(const ElasticSettings& p) {
  WorldConfig w;
  auto& b = w.body;
  b.size = vec3(p.object_size, "object.size");
  b.origin = vec3(p.object_origin, "object.origin");
  const auto& cells = p.object_cells;
  if (cells.size() != 3) throw ConfigError("object.cells", "object.cells must have 3 elements");
  for (int a = 0; a < 3; ++a) b.cells[a] = static_cast<int>(cells[a]);
  b.element = parse_element(p.object_element);
  b.young_modulus = p.object_young_modulus;
  b.poisson_ratio = p.object_poisson_ratio;
  b.density = p.object_density;
  b.gravity = vec3(p.gravity, "gravity");
  const auto& cl = p.object_clamped;
  if (cl == "none")
    b.clamped.reset();
  else
    b.clamped = parse_face(cl);
  b.clamp_depth = p.object_clamp_depth;
  b.grasps.clear();
  for (const auto& g : p.object_grasps) b.grasps.push_back(parse_grasp_region(g));
  b.grasp_depth = p.object_grasp_depth;
  const Face mf = parse_face(p.object_marker_face);
  b.markers.clear();
  for (const auto& row : p.object_markers) {
    if (row.size() != 2) throw ConfigError("object.markers", "every marker row must be [a, b]");
    b.markers.push_back({mf, row[0], row[1]});
  }
  b.table.enabled = p.table_enabled;
  b.table.height = p.table_height;
  b.table.stiffness = p.table_stiffness;
  b.solver.tolerance = p.solver_tolerance;
  b.solver.max_iterations = p.solver_max_iterations;
  b.solver.tangent = p.solver_tangent == "always" ? Tangent::Always : Tangent::Adaptive;
  auto& c = w.camera;
  c.width = p.camera_width;
  c.height = p.camera_height;
  c.fx = p.camera_fx;
  c.fy = p.camera_fy;
  c.cx = p.camera_cx;
  c.cy = p.camera_cy;
  const auto& d = p.camera_distortion;
  for (std::size_t i = 0; i < 5 && i < d.size(); ++i) c.distortion[i] = d[i];
  c.position = vec3(p.camera_position, "camera.position");
  c.look_at = vec3(p.camera_look_at, "camera.look_at");
  c.up = vec3(p.camera_up, "camera.up");
  c.roll_deg = p.camera_roll_deg;
  c.noise_px = p.camera_noise_px;
  c.intensity_noise = p.camera_intensity_noise;
  c.fps = p.camera_fps;
  w.render.color = p.camera_color;
  w.render.backdrop = p.camera_backdrop == "plain" ? Backdrop::Plain : Backdrop::Table;
  w.render.backdrop_grey = p.camera_backdrop_grey;
  for (std::size_t i = 0; i < 3 && i < p.camera_backdrop_color.size(); ++i)
    w.render.backdrop_color[i] = static_cast<int>(std::lround(p.camera_backdrop_color[i]));
  w.render.grippers = p.camera_draw_grippers;
  w.render.threads = p.camera_render_threads;
  w.render.marker_radius = p.object_marker_radius;
  w.render.texture_ppm = p.object_texture_ppm;
  w.log = p.log;
  return w;
}

}  // namespace

std::vector<ParamSpec> ElasticWorld::params() { return ElasticSettings::spec().params(); }

softservo::Params default_params(const std::vector<ParamSpec>& specs) {
  softservo::Params p;
  for (const auto& s : specs)
    if (s.default_value()) p.set(s.name(), *s.default_value());
  return p;
}

ElasticWorld::ElasticWorld(const softservo::Context& ctx)
    : config_(config_from(ctx.params.as<ElasticSettings>())), seed_(ctx.seed) {
  build();
}

ElasticWorld::ElasticWorld(const WorldConfig& config, std::uint64_t seed) : config_(config), seed_(seed) { build(); }

ElasticWorld::~ElasticWorld() = default;

void ElasticWorld::build() {
  config_.render.seed = seed_;
  try {
    body_ = std::make_unique<ElasticBody>(config_.body);
  } catch (const std::invalid_argument& e) {
    throw ConfigError("object", std::string("sim.elastic: ") + e.what());
  }
  try {
    camera_ = std::make_unique<PinholeCamera>(config_.camera);
  } catch (const std::invalid_argument& e) {
    throw ConfigError("camera", std::string("sim.elastic: ") + e.what());
  }
  renderer_ = std::make_unique<Renderer>(*body_, *camera_, config_.render);
  hidden_cycles_.assign(static_cast<std::size_t>(body_->marker_count()), 0);
  hidden_flags_.assign(static_cast<std::size_t>(body_->marker_count()), 0);
  render_rng_.seed(seed_ * 0x9E3779B97F4A7C15ull + 0x51);
  boxes_.reserve(16);
  force_work_.setZero(3);
}

void ElasticWorld::attach(GraspDriver* d) {
  const int g = d->grasp_index();
  if (g >= body_->grasp_count())
    throw softservo::Error("sim: grasp " + std::to_string(g) + " does not exist (object.grasps has " +
                           std::to_string(body_->grasp_count()) + " entries)");
  for (auto* o : drivers_)
    if (g >= 0 && o->grasp_index() == g)
      throw softservo::Error("sim: grasp " + std::to_string(g) + " is already held by another robot");
  drivers_.push_back(d);
}

void ElasticWorld::detach(GraspDriver* d) {
  drivers_.erase(std::remove(drivers_.begin(), drivers_.end(), d), drivers_.end());
}

int ElasticWorld::total_dof() const {
  int m = 0;
  for (auto* d : drivers_) m += d->driver_dof();
  return m;
}

std::string failure_text(const SolveStats& st) {
  char reached[32];
  std::snprintf(reached, sizeof reached, "%.1f %%", 100.0 * st.reached);
  return std::string("did not converge: ") + (st.failure ? st.failure : "unknown reason") + " (continuation reached " +
         reached + " of the step in " + std::to_string(st.substeps) + " sub-steps; residual " +
         std::to_string(st.residual) + " N after " + std::to_string(st.iterations) +
         " iterations); the body stays at its last equilibrium";
}

SolveStats ElasticWorld::update_grasps_and_solve() {
  for (auto* d : drivers_)
    if (d->grasp_index() >= 0) body_->set_grasp_motion(d->grasp_index(), d->grasp_motion(nullptr));
  return body_->solve();
}

void ElasticWorld::start() {
  const SolveStats st = update_grasps_and_solve();
  if (!st.converged) throw softservo::Error("sim.elastic: the initial equilibrium " + failure_text(st));
  started_ = true;
}

softservo::Status ElasticWorld::advance(double /*t*/, double /*dt*/) {
  const SolveStats st = update_grasps_and_solve();
  ++cycles_;
  for (auto& h : hidden_cycles_)
    if (h > 0) --h;
  if (!st.converged) return softservo::Status::fault("sim.elastic: the quasi-static step " + failure_text(st));
  return softservo::Status::ok();
}

std::vector<std::string> ElasticWorld::log_columns() const {
  if (!config_.log) return {};
  std::vector<std::string> c{"sim_iterations", "sim_factorizations", "sim_residual", "sim_max_disp", "sim_mean_disp"};
  for (int g = 0; g < body_->grasp_count(); ++g)
    for (const char* a : {"x", "y", "z"}) c.push_back("sim_grasp" + std::to_string(g) + "_f" + a);
  return c;
}

void ElasticWorld::log_values(softservo::VectorRef out) const {
  if (!config_.log) return;
  const auto& st = body_->last_stats();
  out[0] = st.iterations;
  out[1] = st.factorizations;
  out[2] = st.residual;
  double mx, mean;
  body_->displacement_summary(mx, mean);
  out[3] = mx;
  out[4] = mean;
  for (int g = 0; g < body_->grasp_count(); ++g)
    out.segment<3>(5 + 3 * g) = const_cast<ElasticBody&>(*body_).grasp_force(g);
}

void ElasticWorld::scene_boxes(std::vector<SolidBox>& out) const {
  out.clear();
  const auto& cfg = body_->config();
  // The clamping fixture: a block behind the clamped face.
  if (cfg.clamped) {
    const Face f = *cfg.clamped;
    const int ax = face_axis(f);
    SolidBox b;
    Eigen::Vector3d c = cfg.origin + 0.5 * cfg.size;
    const double th = 0.02;
    c[ax] = cfg.origin[ax] + (face_is_max(f) ? cfg.size[ax] + cfg.clamp_depth * 0 + th / 2 : -th / 2);
    b.pose.translation() = c;
    b.half = 0.5 * cfg.size + Eigen::Vector3d::Constant(0.008);
    b.half[ax] = th / 2;
    b.albedo = 0.48;
    b.support = true;
    out.push_back(b);
  }
  // The table: a slab under the object's footprint (with a margin), its top
  // at the table plane.
  if (const auto* table = body_->table()) {
    SolidBox b;
    const double th = 0.01;
    b.pose.translation() = Eigen::Vector3d(cfg.origin.x() + 0.5 * cfg.size.x(), cfg.origin.y() + 0.5 * cfg.size.y(),
                                           table->height() - th / 2);
    b.half = Eigen::Vector3d(0.75 * cfg.size.x(), 0.75 * cfg.size.y(), th / 2);
    b.albedo = 0.35;
    b.support = true;
    out.push_back(b);
  }
  if (!config_.render.grippers) return;
  // Gripper jaws on every grasp region, moved with the grasp.
  for (int g = 0; g < body_->grasp_count(); ++g) {
    const auto& box = body_->grasp_box(g);
    const GraspRegion& region = cfg.grasps[g];
    const int jaw_axis = region.jaw_axis();
    for (int side = 0; side < 2; ++side) {
      SolidBox b;
      Eigen::Vector3d lo = box.min() - Eigen::Vector3d::Constant(0.003),
                      hi = box.max() + Eigen::Vector3d::Constant(0.003);
      // Past the grasped face(s) a little outwards, less inwards.
      for (const Face f : {region.face, region.edge_with.value_or(region.face)}) {
        lo[face_axis(f)] = box.min()[face_axis(f)] - (face_is_max(f) ? 0.002 : 0.004);
        hi[face_axis(f)] = box.max()[face_axis(f)] + (face_is_max(f) ? 0.004 : 0.002);
      }
      const double t = 0.006;
      if (side == 0) {
        lo[jaw_axis] = box.max()[jaw_axis];
        hi[jaw_axis] = box.max()[jaw_axis] + t;
      } else {
        lo[jaw_axis] = box.min()[jaw_axis] - t;
        hi[jaw_axis] = box.min()[jaw_axis];
      }
      b.pose = body_->grasp_motion(g) * Eigen::Translation3d(0.5 * (lo + hi));
      b.half = 0.5 * (hi - lo);
      b.albedo = 0.5;
      out.push_back(b);
    }
  }
  for (auto* d : drivers_) d->add_gripper_boxes(out);
}

void ElasticWorld::render(cv::Mat& out) {
  start_render(out);
  finish_render();
}

void ElasticWorld::start_render(cv::Mat& out) {
  scene_boxes(boxes_);
  for (std::size_t i = 0; i < hidden_cycles_.size(); ++i) hidden_flags_[i] = hidden_cycles_[i] != 0;
  renderer_->start_render(*body_, boxes_, hidden_flags_, render_rng_, out);
}

void ElasticWorld::project_markers(Eigen::Ref<Eigen::VectorXd> uv, std::vector<std::uint8_t>& valid) const {
  const int k = body_->marker_count();
  for (int i = 0; i < k; ++i) {
    Eigen::Vector2d p;
    const bool front = camera_->project(body_->marker_position(i), p);
    uv.segment<2>(2 * i) = p;
    valid[static_cast<std::size_t>(i)] =
        front && camera_->inside_image(p) && hidden_cycles_[static_cast<std::size_t>(i)] == 0;
  }
}

bool ElasticWorld::supports_fault(const char* name) const {
  return std::strcmp(name, "stiffness") == 0 || std::strcmp(name, "camera_roll") == 0;
}

bool ElasticWorld::inject_fault(const char* name, double value) {
  if (std::strcmp(name, "stiffness") == 0) {
    if (!(value > 0) || !std::isfinite(value)) return false;
    body_->set_young_modulus(body_->config().young_modulus * value);
    config_.body.young_modulus = body_->config().young_modulus;
    return true;
  }
  if (std::strcmp(name, "camera_roll") == 0) {
    if (!std::isfinite(value)) return false;
    set_camera_roll(config_.camera.roll_deg + value);
    return true;
  }
  return false;
}

void ElasticWorld::set_camera_roll(double roll_deg) {
  config_.camera.roll_deg = roll_deg;
  *camera_ = PinholeCamera(config_.camera);
  renderer_->set_camera_pose(*camera_);
}

void ElasticWorld::hide_marker(int i, int cycles) {
  if (i < 0 || i >= marker_count()) throw softservo::Error("sim: no marker " + std::to_string(i));
  hidden_cycles_[static_cast<std::size_t>(i)] = cycles < 0 ? -1 : cycles;
}

ElasticWorld& world_of(const softservo::Context& ctx, const char* component) {
  if (!ctx.world)
    throw softservo::Error(std::string(component) +
                           " needs a simulated world: add a [world] table with plugin = \"sim.elastic\"");
  auto* w = dynamic_cast<ElasticWorld*>(ctx.world);
  if (!w)
    throw softservo::Error(std::string(component) +
                           " needs [world] plugin = \"sim.elastic\" (this pipeline's "
                           "world is another plugin)");
  return *w;
}

void check_grasp_exists(const ElasticWorld& world, int grasp, const char* component, const std::string& hint) {
  const int count = world.body().grasp_count();
  if (grasp >= count)
    throw softservo::ConfigError("grasp", std::string(component) + ": grasp " + std::to_string(grasp) +
                                              " does not exist (world.object.grasps has " + std::to_string(count) +
                                              hint + ")");
}

}  // namespace softservo::sim
