// One control cycle of the methods, timed per stage: evaluate the feature
// blocks of η from the tracked points, update Broyden (eq. 9) and compute the
// robust passivity law (eq. 17, with its robust inverse of Â). The plant is a
// fixed random linear map so every cycle does real work (Â keeps changing).
// Each m runs twice on the same seed: with the law's solver as shipped (LU
// where Â is provably well conditioned, else SVD) and forced to the SVD (the
// law before the fast path), so both figures and their ratio come from one
// run. Prints median and 99th-percentile nanoseconds per stage, and the share
// of cycles the fast path took; asserts nothing.
#include "controllers/passivity_controllers.hpp"
#include "estimators/broyden_estimator.hpp"
#include "features/angle_feature.hpp"
#include "features/curvature_feature.hpp"
#include "features/point_feature.hpp"

#include <softservo/linalg.hpp>
#include <softservo/params.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <string>
#include <vector>

using namespace softservo;

namespace {

Context context(const std::vector<ParamSpec>& specs, int m, int points) {
  Context ctx;
  for (const auto& s : specs)
    if (s.default_value()) ctx.params.set(s.name(), *s.default_value());
  ctx.task_dim = m;
  ctx.feature_points = points;
  return ctx;
}

struct Block {
  std::unique_ptr<Feature> feature;
  int first_point;  // index into the tracked points
  int points;
};

// η layouts of the paper's experiments: m = 2 point (Fig. 7); 3 point+angle
// (Fig. 11a); 4 point+angle+curvature; 6 two points+angle+curvature; 8 three
// points+angle+curvature.
std::vector<Block> layout(int m) {
  std::vector<Block> blocks;
  int next = 0;
  auto add = [&](std::unique_ptr<Feature> f, int points) {
    blocks.push_back({std::move(f), next, points});
    next += points;
  };
  auto point = [&] {
    add(std::make_unique<features::PointFeature>(context(features::PointFeature::params(), m, 1)), 1);
  };
  auto angle = [&] {
    add(std::make_unique<features::AngleFeature>(context(features::AngleFeature::params(), m, 2)), 2);
  };
  auto curvature = [&] {
    add(std::make_unique<features::CurvatureFeature>(context(features::CurvatureFeature::params(), m, 3)), 3);
  };
  for (int i = 0; i < (m == 8 ? 3 : m == 6 ? 2 : 1); ++i) point();
  if (m >= 3) angle();
  if (m >= 4) curvature();
  return blocks;
}

struct Stats {
  std::vector<double> ns;
  void add(double v) { ns.push_back(v); }
  double quantile(double q) {
    std::sort(ns.begin(), ns.end());
    return ns[static_cast<std::size_t>(q * (ns.size() - 1))];
  }
};

double elapsed_ns(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double, std::nano>(b - a).count();
}

// The per-stage timings of one m with one solver method.
struct CycleCost {
  Stats features, broyden, law, total;
  double fast_share = 0.0;    // of the timed cycles whose Â⁻¹ came from the LU
  double damped_share = 0.0;  // of the timed cycles flagged near_singular (the SVD damped)
};

CycleCost run_cycles(int m, RobustSolver::Method method) {
  auto blocks = layout(m);
  int k = 0;
  for (auto& b : blocks) k = std::max(k, b.first_point + b.points);
  estimators::BroydenEstimator est(context(estimators::BroydenEstimator::params(), m, 0));
  controllers::RobustPassivityController law(context(controllers::RobustPassivityController::params(), m, 0));
  law.reset(m);
  law.law().solver().set_method(method);
  std::mt19937_64 rng(1);
  std::normal_distribution<double> n(0.0, 1.0);
  Matrix P(2 * k, m);  // s = s0 + P x: a linear "object + camera"
  for (int i = 0; i < 2 * k; ++i)
    for (int j = 0; j < m; ++j) P(i, j) = 400.0 * n(rng);
  Vector s0(2 * k);
  for (int i = 0; i < 2 * k; ++i) s0(i) = 100.0 + 50.0 * i + 7.0 * (i % 3);

  Vector x = Vector::Zero(m), x_prev = x, eta(m), eta_prev(m), target(m), s(2 * k), deta(m), dx(m), err(m);
  std::vector<Matrix> jacs;
  for (auto& b : blocks) jacs.emplace_back(b.feature->dimension(), 2 * b.points);
  auto eval_features = [&] {
    int row = 0;
    for (std::size_t i = 0; i < blocks.size(); ++i) {
      const int d = blocks[i].feature->dimension();
      blocks[i].feature->eval(s.segment(2 * blocks[i].first_point, 2 * blocks[i].points), eta.segment(row, d), jacs[i]);
      row += d;
    }
  };
  s = s0;
  eval_features();
  eta_prev = eta;
  target = eta + Vector::Constant(m, 5.0);
  est.reset(eta, x);
  ControlOutput out(m);
  CycleCost cost;
  int fast = 0, damped = 0, timed = 0;
  const double dt = 0.004;
  for (int cycle = 0; cycle < 21000; ++cycle) {
    const double t = cycle * dt;
    s.noalias() = s0 + P * x;
    const auto t0 = std::chrono::steady_clock::now();
    eval_features();
    const auto t1 = std::chrono::steady_clock::now();
    deta = eta - eta_prev;  // the host's differences, outside the timed stages
    dx = x - x_prev;
    err = eta - target;
    const auto t1b = std::chrono::steady_clock::now();
    est.update(EstimatorInput{t, dt, eta, x, deta, dx});
    const auto t2 = std::chrono::steady_clock::now();
    law.update(ControlInput{t, dt, err, eta, x, est.jacobian()}, out);
    const auto t3 = std::chrono::steady_clock::now();
    if (cycle >= 1000) {  // warm-up excluded
      cost.features.add(elapsed_ns(t0, t1));
      cost.broyden.add(elapsed_ns(t1b, t2));
      cost.law.add(elapsed_ns(t2, t3));
      cost.total.add(elapsed_ns(t0, t1) + elapsed_ns(t1b, t3));
      fast += law.law().solver().last_path() == RobustSolver::Path::lu;
      damped += out.near_singular;
      ++timed;
    }
    eta_prev = eta;
    x_prev = x;
    // keep moving (a small dither keeps Broyden updating) but stay near the start
    x += dt * out.u.cwiseMax(-0.05).cwiseMin(0.05);
    x += 1e-5 * Vector::NullaryExpr(m, [&] { return n(rng); });
    x *= 0.999;
  }
  cost.fast_share = static_cast<double>(fast) / timed;
  cost.damped_share = static_cast<double>(damped) / timed;
  return cost;
}

std::string cell(Stats& st) {
  char b[32];
  std::snprintf(b, sizeof b, "%6.0f / %6.0f", st.quantile(0.5), st.quantile(0.99));
  return b;
}

}  // namespace

int main() {
  std::printf("one control cycle of the methods (ns; median / p99 over 20000 cycles)\n");
  std::printf("law = robust_passivity as shipped (LU fast path, SVD near singular); law_svd = forced to the SVD\n");
  std::printf("fast%% = cycles solved by the LU; damped%% = cycles the SVD damped (near_singular)\n");
  std::printf("%2s  %15s  %15s  %15s  %15s  %5s  %7s  %15s  %15s  %13s\n", "m", "features", "broyden", "law", "total",
              "fast%", "damped%", "law_svd", "total_svd", "total_svd/tot");
  for (int m : {2, 3, 4, 6, 8}) {
    CycleCost fast = run_cycles(m, RobustSolver::Method::automatic);
    CycleCost svd = run_cycles(m, RobustSolver::Method::svd);
    const double ratio = svd.total.quantile(0.5) / fast.total.quantile(0.5);
    std::printf("%2d  %15s  %15s  %15s  %15s  %5.1f  %7.1f  %15s  %15s  %13.2f\n", m, cell(fast.features).c_str(),
                cell(fast.broyden).c_str(), cell(fast.law).c_str(), cell(fast.total).c_str(), 100.0 * fast.fast_share,
                100.0 * fast.damped_share, cell(svd.law).c_str(), cell(svd.total).c_str(), ratio);
  }
  return 0;
}
