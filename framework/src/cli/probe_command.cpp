// `softservo probe CONFIG [--set KEY=VALUE]...`: builds the pipeline, starts
// its devices and takes the first measurement as a run would — x, the first
// frame, the tracker's points — then prints the dimensions, every tracked
// point s, and each feature block's η beside its target, and stops the
// robots. Nothing is commanded. For setting up a shape task: which point
// index is which marker, what η the object shows now, what m and n are.
#include "cli/commands.hpp"
#include "cli/load.hpp"
#include "run/pipeline.hpp"
#include "util/messages.hpp"

#include <softservo/angles.hpp>
#include <softservo/interrupt.hpp>

#include <fmt/format.h>

#include <iostream>

namespace softservo::host {

namespace {

std::string numbers(VectorCRef v) {
  std::string out = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) out += fmt::format("{}{:.6g}", i ? ", " : "", v(i));
  return out + "]";
}

std::string indices(const std::vector<int>& v) {
  std::string out = "[";
  for (std::size_t i = 0; i < v.size(); ++i) out += fmt::format("{}{}", i ? ", " : "", v[i]);
  return out + "]";
}

void print_dimensions(const Pipeline& p, const PipelineConfig& cfg, int k) {
  std::cout << fmt::format("{}: m = {} task coordinates, k = {} tracked points\n", cfg.path, p.m, k);
  for (std::size_t i = 0; i < p.features.size(); ++i) {
    const FeatureSlot& f = p.features[i];
    std::cout << fmt::format("  {} ({}): n = {} points {}, η[{}..{}] ({} values{})\n", f.table, f.feature_name,
                             f.points.size(), indices(f.points), f.offset, f.offset + f.dim - 1, f.dim,
                             f.feature->unit().empty() ? "" : ", " + f.feature->unit());
  }
  for (std::size_t i = 0; i < p.robots.size(); ++i)
    std::cout << fmt::format("  {} ({}): x[{}..{}] ({} DOF)\n", p.robots[i].table, cfg.robots[i].plugin,
                             p.robots[i].offset, p.robots[i].offset + p.robots[i].dof - 1, p.robots[i].dof);
}

void print_points(const PointSet& s) {
  std::cout << "s (first frame, px):\n";
  for (int j = 0; j < s.size(); ++j)
    std::cout << fmt::format("  {:>3}  ({:.6g}, {:.6g}){}\n", j, s.uv(2 * j), s.uv(2 * j + 1),
                             s.valid[static_cast<std::size_t>(j)] ? "" : "  invalid");
}

void print_features(Pipeline& p, const PointSet& s) {
  std::cout << "η (first frame):\n";
  for (auto& f : p.features) {
    for (std::size_t j = 0; j < f.points.size(); ++j)
      f.s_local.segment(2 * static_cast<Eigen::Index>(j), 2) = s.uv.segment(2 * f.points[j], 2);
    Vector eta(f.dim);
    const FeatureStatus st = f.feature->eval(f.s_local, eta, f.jac);
    const Vector target = p.target.segment(f.offset, f.dim);
    Vector error(f.dim);  // an angle's error the short way round, as the run takes it
    wrapped_difference(eta, target, p.periods.segment(f.offset, f.dim), error);
    std::cout << fmt::format("  {:<12} η = {}  target {}  Δη = {}{}\n", f.table, numbers(eta), numbers(target),
                             numbers(error), st == FeatureStatus::Degenerate ? "  (degenerate)" : "");
  }
}

// The devices started and the first measurement taken, as a run's set-up.
PointSet first_measurement(Pipeline& p, const PipelineConfig& cfg, Vector& x) {
  if (p.camera) p.camera->start();
  for (auto& rb : p.robots) rb.robot->start();
  if (p.world) p.world->start();
  x = Vector::Zero(p.n);  // the robots' coordinates: n of them, fewer than m when m > n
  for (auto& rb : p.robots) rb.robot->read(x.segment(rb.offset, rb.dof));
  Frame frame;
  if (p.camera && !p.camera->grab(0.0, frame)) throw Error("[camera] gave no first frame");
  PointSet s;
  p.tracker->init(p.camera ? &frame : nullptr, TrackContext{0.0, x}, s);
  const int k = p.tracker->point_count();
  if (s.size() != k) s.resize(k);
  p.check_points(cfg, k);
  return s;
}

}  // namespace

int probe_command(const CommonOptions& common, const std::string& config, const std::vector<std::string>& overrides) {
  std::unique_ptr<Pipeline> pipeline;
  try {
    auto loaded = load_pipeline(common, config, overrides);
    pipeline = std::make_unique<Pipeline>(Pipeline::build(loaded.config, *loaded.registry));
    Vector x;
    const PointSet s = first_measurement(*pipeline, loaded.config, x);
    print_dimensions(*pipeline, loaded.config, s.size());
    std::cout << "x (robots) = " << numbers(x) << "\n";
    print_points(s);
    print_features(*pipeline, s);
    for (auto& rb : pipeline->robots) rb.robot->stop();
    return kExitOk;
  } catch (const std::exception& e) {
    if (pipeline)
      for (auto& rb : pipeline->robots) rb.robot->stop();
    print_error(e.what());
    return kExitUsage;
  }
}

}  // namespace softservo::host
