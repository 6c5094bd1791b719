// `linear`: a tracker that needs no images. Its k points are an affine image
// of the robots' coordinates, seen through a camera that may be rolled about
// its optical axis:
//
//     s_j = c + R(roll) · (s0_j + B_j · x − c) + noise
//
// with c the principal point and B_j the 2 rows of B for point j. It stands
// in for an elastic object with a constant deformation Jacobian, so that a
// model-free law can be tested against a known plant (and a rolled camera).
#pragma once

#include "softservo/deferred_pixels.hpp"
#include "softservo/tracker.hpp"

#include <random>

namespace softservo::testworld {

class LinearTracker final : public Tracker, public PixelFree {
 public:
  explicit LinearTracker(const Context& ctx);
  static std::vector<ParamSpec> params();

  void init(const Frame* first, const TrackContext& ctx, PointSet& s) override;
  void track(const Frame* frame, const TrackContext& ctx, PointSet& s) override;
  int point_count() const override { return static_cast<int>(s0_.size() / 2); }

 private:
  void project(VectorCRef x, PointSet& s);
  Vector s0_;  // 2k, unrolled rest positions
  Matrix B_;   // 2k × m, already rotated by the roll
  Eigen::Vector2d center_;
  Eigen::Matrix2d R_;
  double noise_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> gauss_{0.0, 1.0};
};

}  // namespace softservo::testworld
