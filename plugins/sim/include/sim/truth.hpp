// sim/truth.hpp — sim.truth, a tracker: the exact marker projections
// (+ optional noise), validity included. It finds the world through
// Context::world (world_of()).
#pragma once

#include "sim/world.hpp"

#include <softservo/deferred_pixels.hpp>
#include <softservo/tracker.hpp>

#include <random>
#include <vector>

namespace softservo::sim {

class SimTruth final : public softservo::Tracker, public softservo::PixelFree {
 public:
  static std::vector<softservo::ParamSpec> params();
  explicit SimTruth(const softservo::Context& ctx);
  void init(const softservo::Frame* first, const softservo::TrackContext& ctx, softservo::PointSet& s) override;
  void track(const softservo::Frame* frame, const softservo::TrackContext& ctx, softservo::PointSet& s) override;
  int point_count() const override { return world_.marker_count(); }

 private:
  ElasticWorld& world_;
  double noise_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace softservo::sim
