// sim/world.hpp — `sim.elastic`: the simulated scene shared by the sim.*
// components of one pipeline: the elastic body, the camera that looks at it
// (never told to the controllers) and the robots that hold it.
//
// Per control period (virtual clock) the host calls, in this order:
//   robots.read → camera.grab → tracker.track → … → robots.command(u, dt)
//   → world.advance(t, dt)
// so sim robots integrate their joints in command() and the world, in
// advance(), moves each grasp to its robot's new pose and solves the
// quasi-static equilibrium (warm-started from the last one).
//
// The class is usable without the host (tests, the vision helpers' footage):
//   softservo::sim::ElasticWorld w(softservo::sim::WorldConfig{});      // defaults
//   w.start();                                     // initial equilibrium
//   w.body().set_grasp_motion(0, T); w.body().solve();
//   w.render(image);  w.project_markers(uv, valid);
#pragma once

#include "sim/body.hpp"
#include "sim/camera_model.hpp"
#include "sim/renderer.hpp"
#include "sim/silhouette.hpp"

#include <softservo/component.hpp>
#include <softservo/fault_target.hpp>
#include <softservo/world.hpp>

#include <memory>
#include <random>
#include <string>
#include <vector>

namespace softservo::sim {

// A sim robot that moves a grasp of the body (sim.arm, sim.rotary).
class GraspDriver {
 public:
  virtual ~GraspDriver();
  // Index into the world's grasp regions, or -1 (not attached).
  virtual int grasp_index() const = 0;
  // Number of task coordinates (its slice of x).
  virtual int driver_dof() const = 0;
  // The rigid motion (from rest) its grasp would have if its coordinates
  // were x + delta; delta has driver_dof() entries (nullptr = zero). [loop]
  virtual Eigen::Isometry3d grasp_motion(const double* delta) const = 0;
  // Appends the boxes that draw its gripper at the current pose. [loop]
  virtual void add_gripper_boxes(std::vector<SolidBox>& /*out*/) const {}
};

struct WorldConfig {
  BodyConfig body;
  CameraConfig camera;
  RenderOptions render;
  bool log = false;  // extra per-cycle log columns
  WorldConfig() { body.markers = default_markers(); }
};

// Faults it can make for the host's [[faults]]: "stiffness" (factor on
// Young's modulus) and "camera_roll" (step of camera.roll_deg, degrees).
class ElasticWorld : public softservo::World, public softservo::FaultTarget {
 public:
  static std::vector<softservo::ParamSpec> params();
  // From the host's resolved parameters (throws ConfigError naming the key).
  explicit ElasticWorld(const softservo::Context& ctx);
  // Directly, for tests and tools.
  explicit ElasticWorld(const WorldConfig& config, std::uint64_t seed = 1);
  ~ElasticWorld() override;

  // softservo::World
  void start() override;
  softservo::Status advance(double t, double dt) override;
  std::vector<std::string> log_columns() const override;
  void log_values(softservo::VectorRef out) const override;

  // softservo::FaultTarget
  bool supports_fault(const char* name) const override;
  bool inject_fault(const char* name, double value) override;

  // Rolls the camera to an absolute roll_deg (keeps everything else).
  void set_camera_roll(double roll_deg);

  const WorldConfig& config() const { return config_; }
  ElasticBody& body() { return *body_; }
  const ElasticBody& body() const { return *body_; }
  const PinholeCamera& camera() const { return *camera_; }
  bool started() const { return started_; }

  // Attached robots, in the order they attached (= [[robots]] order).
  void attach(GraspDriver* d);  // throws softservo::Error on a taken or unknown grasp
  void detach(GraspDriver* d);
  const std::vector<GraspDriver*>& drivers() const { return drivers_; }
  int total_dof() const;

  // Moves every attached grasp to its driver's pose and solves. [loop]
  SolveStats update_grasps_and_solve();

  // Renders the current state (grippers included) into `out` (8-bit grey,
  // or BGR with render.color). Uses the world's noise stream.
  void render(cv::Mat& out);
  // render() in two parts (Renderer::start_render): the scene is taken now,
  // the pixels are finished by finish_render() (or the next render) while
  // the world may be stepped meanwhile. `out` must not move until then.
  void start_render(cv::Mat& out);
  void finish_render() { renderer_->finish_render(); }
  // A render follows within about a control cycle: lets the renderer's
  // helper thread wake now rather than when the frame is drawn. [loop]
  void prepare_render() { renderer_->prepare(); }

  // Exact projections (with distortion) of every marker: uv 2k, valid k.
  // A marker is invalid when it is behind the camera, outside the image,
  // or hidden. [loop]
  void project_markers(Eigen::Ref<Eigen::VectorXd> uv, std::vector<std::uint8_t>& valid) const;
  int marker_count() const { return body_->marker_count(); }

  // The body's true outline in the current image: the outer boundary of
  // its projection, counter-clockwise on screen (sim/silhouette.hpp),
  // without the grippers or anything else that may hide part of it. False
  // when no part of the body faces the camera.
  bool true_outline(softservo::outline::Points& out) const { return silhouette_.compute(*body_, *camera_, out); }

  // Fault injection: marker i is hidden (not drawn, reported invalid) for
  // the next `cycles` calls of advance(); cycles < 0 = until unhidden.
  void hide_marker(int i, int cycles);
  void unhide_marker(int i) { hidden_cycles_.at(static_cast<std::size_t>(i)) = 0; }
  bool marker_hidden(int i) const { return hidden_cycles_[static_cast<std::size_t>(i)] != 0; }

  std::uint64_t seed() const { return seed_; }

 private:
  void build();
  void scene_boxes(std::vector<SolidBox>& out) const;

  WorldConfig config_;
  std::uint64_t seed_;
  std::unique_ptr<ElasticBody> body_;
  std::unique_ptr<PinholeCamera> camera_;
  std::unique_ptr<Renderer> renderer_;
  std::vector<GraspDriver*> drivers_;
  std::vector<int> hidden_cycles_;
  std::vector<std::uint8_t> hidden_flags_;
  std::vector<SolidBox> boxes_;
  std::mt19937_64 render_rng_;
  bool started_ = false;
  long cycles_ = 0;
  mutable Eigen::VectorXd force_work_;
  mutable Silhouette silhouette_;  // scratch of true_outline()
};

// Why a solve failed, for fault messages: "did not converge: <reason>
// (continuation reached …)".
std::string failure_text(const SolveStats& st);

// The world of a pipeline, for the other sim components: throws
// softservo::Error if the pipeline has no [world] or it is not sim.elastic.
ElasticWorld& world_of(const softservo::Context& ctx, const char* component);

// Throws the `grasp` key's ConfigError when the body has no grasp region
// `grasp` (-1, not attached, always exists); `hint` ends the message.
void check_grasp_exists(const ElasticWorld& world, int grasp, const char* component, const std::string& hint = "");

// Default values of a component's parameters (for tests and tools that build
// components without the host).
softservo::Params default_params(const std::vector<softservo::ParamSpec>& specs);

}  // namespace softservo::sim
