// contour_scenes.hpp — rendered scenes for the `contour` tracker's tests,
// benchmark and figures: the sponge and the foam beam of the shape tasks
// against the simulator's plain backdrop, deformed by moving their grasps,
// with the true outline (sim.outline) to compare with, and an overlay of
// both for a person to look at.
#pragma once

#include "contour.hpp"
#include "outline_geometry.hpp"
#include "sim/outline_truth.hpp"
#include "sim/world.hpp"

#include <softservo/component.hpp>

#include <opencv2/core.hpp>

#include <map>
#include <memory>
#include <string>

namespace contour_test {

struct SceneOptions {
  bool beam = false;      // the 300 mm foam beam (clamped at x-, held at x+) instead of the sponge
  bool grippers = true;   // draw the grippers (they hide part of the outline)
  bool color = true;      // BGR: a yellow object on a blue cloth, grey grippers
  double roll_deg = 0.0;  // camera roll about its optical axis
  double noise_px = 0.0;  // σ of the rendered vertices' jitter
  double intensity_noise = 1.0;
  bool dot = false;  // a dark dot painted near the sponge's outline (start = "dot"; marker 0)
};

// The world of a scene: the sponge held at both ends (x- and x+) by two
// grippers, or the beam of configs/shape/beam_s_bend.toml, in front of the
// plain backdrop.
std::unique_ptr<softservo::sim::ElasticWorld> make_world(const SceneOptions& o);

// Moves the grasps by a fraction `amount` (0 = rest, 1 = the test's largest
// deformation) of a squeeze with a lift and a twist (sponge), or of an
// S-bend (beam), and solves.
void deform(softservo::sim::ElasticWorld& w, const SceneOptions& o, double amount);

// A Context with the declared defaults of `specs`, then `overrides`.
softservo::Context context(const std::vector<softservo::ParamSpec>& specs,
                           const std::map<std::string, softservo::Value>& overrides = {},
                           softservo::World* world = nullptr);

// The tracker settings that suit the scene: the yellow_blue channel with a
// threshold between the grippers and the sponge in colour, Otsu in grey;
// `overrides` on top.
std::map<std::string, softservo::Value> tracker_settings(const SceneOptions& o,
                                                         std::map<std::string, softservo::Value> overrides = {});

// How far the tracked points are from the true outline.
struct Agreement {
  int valid = 0, invalid = 0;
  double max = 0, rms = 0;  // px, over the valid points
};
Agreement agreement(const softservo::PointSet& s, const softservo::outline::Polyline& truth);

// The rendered image with the true outline (thin blue) and the tracked
// points (green valid, red invalid, the first one ringed), cropped around
// the object and scaled up `zoom` times.
cv::Mat overlay(const cv::Mat& image, const softservo::outline::Points& truth, const softservo::PointSet& s,
                int zoom = 2);

// Writes `img` to $SOFTSERVO_CONTOUR_FIGURES/name.png when that variable
// names a directory (the figures of docs/simulator.md); otherwise nothing.
void maybe_write(const std::string& name, const cv::Mat& img);

}  // namespace contour_test
