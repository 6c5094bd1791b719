// sim.truth: the exact marker projections of the simulated world, as a tracker.
#include "sim/truth.hpp"

#include <softservo/settings.hpp>

#include <cmath>

namespace softservo::sim {

using softservo::ParamSpec;
using softservo::SettingsSpec;

namespace {

struct TruthSettings {
  double extra_noise_px;
  static const SettingsSpec<TruthSettings>& spec() {
    static const auto spec = [] {
      SettingsSpec<TruthSettings> s;
      s.field("extra_noise_px", &TruthSettings::extra_noise_px)
          .def(0.0)
          .range(0, 50)
          .unit("px")
          .doc("Gaussian noise added on top of world.camera.noise_px");
      return s;
    }();
    return spec;
  }
};

}  // namespace

std::vector<ParamSpec> SimTruth::params() { return TruthSettings::spec().params(); }

SimTruth::SimTruth(const softservo::Context& ctx)
    : world_(world_of(ctx, "sim.truth")), rng_(ctx.seed * 0x2545F4914F6CDD1Dull + 0x7275746873ull) {
  const double a = world_.camera().config().noise_px, b = ctx.params.as<TruthSettings>().extra_noise_px;
  noise_ = std::sqrt(a * a + b * b);
}

void SimTruth::init(const softservo::Frame* frame, const softservo::TrackContext& ctx, softservo::PointSet& s) {
  s.resize(world_.marker_count());
  track(frame, ctx, s);
}

void SimTruth::track(const softservo::Frame*, const softservo::TrackContext&, softservo::PointSet& s) {
  if (s.size() != world_.marker_count()) s.resize(world_.marker_count());  // init() was skipped
  world_.project_markers(s.uv, s.valid);
  if (noise_ > 0)
    for (Eigen::Index i = 0; i < s.uv.size(); ++i) s.uv[i] += noise_ * normal_(rng_);
}

}  // namespace softservo::sim
