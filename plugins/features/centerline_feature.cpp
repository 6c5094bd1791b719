#include "features/centerline_feature.hpp"

#include <softservo/error.hpp>
#include <softservo/settings.hpp>

#include "features/feature_checks.hpp"

#include <Eigen/Cholesky>

#include <cmath>
#include <string>

namespace softservo::features {

namespace {

struct CenterlineSettings {
  int degree;
  std::string parameter;
  std::string ends;
  double min_length;

  static const SettingsSpec<CenterlineSettings>& spec() {
    using S = CenterlineSettings;
    static const auto spec = [] {
      SettingsSpec<S> s;
      s.field("degree", &S::degree)
          .def(std::int64_t{3})
          .range(1, CenterlineFeature::kMaxDegree)
          .doc("d: degree of the Bézier curve; η is its d + 1 control points (2d + 2 values)");
      s.field("parameter", &S::parameter)
          .def("index")
          .one_of({"index", "chord"})
          .doc(
              "the curve parameter of point j: index j/(N-1) (points equally spaced along the line, as "
              "`contour` gives them; η linear in s) or chord (the fraction of the polyline's length up to it)");
      s.field("ends", &S::ends)
          .def("free")
          .one_of({"free", "fixed"})
          .doc(
              "fixed: the curve passes through the first and last point (P_0, P_d are those points); free: all "
              "control points are fitted");
      s.field("min_length", &S::min_length)
          .def(1.0)
          .at_least(0)
          .unit("px")
          .doc("a polyline shorter than this is flagged degenerate (collapsed)");
      return s;
    }();
    return spec;
  }
};

constexpr int kMax = CenterlineFeature::kMaxDegree + 1;
using SmallMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, kMax, kMax>;
using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMax, 1>;
using Points = Eigen::Matrix<double, Eigen::Dynamic, 2, 0, kMax, 2>;

// Bernstein basis of degree d at t, and its derivative in t.
void bernstein(int d, double t, double* b, double* db) {
  // b_{m,d} by de Casteljau's triangle, from which b' = d (b_{m−1,d−1} − b_{m,d−1}).
  double lower[kMax] = {1.0};
  for (int deg = 1; deg < d; ++deg) {
    for (int m = deg; m >= 0; --m) lower[m] = (m < deg ? (1 - t) * lower[m] : 0.0) + (m > 0 ? t * lower[m - 1] : 0.0);
  }
  // lower = basis of degree d − 1 (d ≥ 1).
  for (int m = 0; m <= d; ++m) {
    const double lo_m = m < d ? lower[m] : 0.0, lo_prev = m > 0 ? lower[m - 1] : 0.0;
    b[m] = (1 - t) * lo_m + t * lo_prev;
    db[m] = d * (lo_prev - lo_m);
  }
}

}  // namespace

std::vector<ParamSpec> CenterlineFeature::params() { return CenterlineSettings::spec().params(); }

CenterlineFeature::CenterlineFeature(const Context& ctx) {
  const auto conf = ctx.params.as<CenterlineSettings>();
  require_at_least_points(ctx, 2, "centerline");
  n_ = ctx.feature_points;
  degree_ = conf.degree;
  if (n_ < degree_ + 1)
    throw ConfigError("degree", "centerline: a curve of degree " + std::to_string(degree_) + " needs at least " +
                                    std::to_string(degree_ + 1) + " points, the feature has " + std::to_string(n_) +
                                    "; use degree <= " + std::to_string(n_ - 1) + " or more points");
  chord_ = conf.parameter == "chord";
  fixed_ends_ = conf.ends == "fixed";
  min_length_ = conf.min_length;
  t_.assign(static_cast<std::size_t>(n_), 0.0);
  seg_.assign(static_cast<std::size_t>(n_ - 1), 0.0);
  G_.assign(static_cast<std::size_t>(n_) * kMax * 2, 0.0);
}

bool CenterlineFeature::parameters(VectorCRef s, bool& chord, double& total) const {
  const int N = n_;
  const auto pt = [&](int j) { return Eigen::Vector2d(s(2 * j), s(2 * j + 1)); };
  total = 0.0;
  bool coincident = false;
  for (int i = 0; i + 1 < N; ++i) {
    seg_[i] = (pt(i + 1) - pt(i)).norm();
    total += seg_[i];
    coincident = coincident || seg_[i] < kCoincidentPx;
  }
  bool degenerate = !(total >= min_length_);
  chord = chord_ && !coincident && total > 0.0;
  if (chord_ && !chord) degenerate = true;
  // Chord parameters move with the direction between consecutive points,
  // which turns fast where two are close: below 5 % of the mean spacing
  // their derivative is too steep to trust (flagged; still exact and finite).
  if (chord)
    for (int i = 0; i + 1 < N; ++i)
      if (seg_[i] < kCloseFraction * total / (N - 1)) degenerate = true;
  if (chord) {
    double acc = 0.0;
    t_[0] = 0.0;
    for (int j = 1; j < N; ++j) {
      acc += seg_[j - 1];
      t_[j] = acc / total;
    }
    t_[N - 1] = 1.0;
  } else {
    for (int j = 0; j < N; ++j) t_[j] = static_cast<double>(j) / (N - 1);
  }
  return degenerate;
}

void CenterlineFeature::add_chord_terms(VectorCRef s, int nf, double total, MatrixRef jac) const {
  // ∂P/∂ℓ_i = (Σ_{j>i} G_j − Σ_j t_j G_j) / ℓ, then ℓ_i through its two points.
  const int N = n_, off = fixed_ends_ ? 1 : 0;
  const auto pt = [&](int j) { return Eigen::Vector2d(s(2 * j), s(2 * j + 1)); };
  const auto G = [&](int j, int m, int c) { return G_[(static_cast<std::size_t>(j) * kMax + m) * 2 + c]; };
  Points W = Points::Zero(nf, 2), suffix = Points::Zero(nf, 2);
  for (int j = 0; j < N; ++j)
    for (int m = 0; m < nf; ++m)
      for (int c = 0; c < 2; ++c) W(m, c) += t_[j] * G(j, m, c);
  for (int i = N - 2; i >= 0; --i) {
    for (int m = 0; m < nf; ++m)
      for (int c = 0; c < 2; ++c) suffix(m, c) += G(i + 1, m, c);
    const Eigen::Vector2d g = (pt(i + 1) - pt(i)) / seg_[i];
    for (int m = 0; m < nf; ++m)
      for (int c = 0; c < 2; ++c) {
        const double h = (suffix(m, c) - W(m, c)) / total;
        const int row = 2 * (off + m) + c;
        for (int e = 0; e < 2; ++e) {
          jac(row, 2 * (i + 1) + e) += h * g(e);
          jac(row, 2 * i + e) -= h * g(e);
        }
      }
  }
}

FeatureStatus CenterlineFeature::eval(VectorCRef s, VectorRef eta, MatrixRef jac) const {
  jac.setZero();
  eta.setZero();
  if (!s.allFinite()) return FeatureStatus::Degenerate;
  const int N = n_, d = degree_, q = d + 1;
  const auto pt = [&](int j) { return Eigen::Vector2d(s(2 * j), s(2 * j + 1)); };

  double total = 0.0;
  bool chord = false;
  const bool degenerate = parameters(s, chord, total);

  // The fitted control points: all, or the interior ones with the ends pinned.
  const int off = fixed_ends_ ? 1 : 0;
  const int nf = fixed_ends_ ? d - 1 : q;
  double b[kMax], db[kMax];
  Points P = Points::Zero(q, 2);
  if (fixed_ends_) {
    P.row(0) = pt(0).transpose();
    P.row(d) = pt(N - 1).transpose();
  }
  SmallMatrix M = SmallMatrix::Zero(nf, nf);
  Points rhs = Points::Zero(nf, 2);
  for (int j = 0; j < N; ++j) {
    bernstein(d, t_[j], b, db);
    Eigen::Vector2d r = pt(j);
    if (fixed_ends_) r -= b[0] * pt(0) + b[d] * pt(N - 1);
    for (int m = 0; m < nf; ++m) {
      rhs.row(m) += b[off + m] * r.transpose();
      for (int k = 0; k < nf; ++k) M(m, k) += b[off + m] * b[off + k];
    }
  }
  const Eigen::LLT<SmallMatrix> llt(M);
  if (nf > 0) P.middleRows(off, nf) = llt.solve(rhs);
  for (int m = 0; m < q; ++m) {
    eta(2 * m) = P(m, 0);
    eta(2 * m + 1) = P(m, 1);
  }

  // ∂P/∂s through the right-hand side: K_j = M⁻¹ b_fitted(t_j).
  if (fixed_ends_)
    for (int c = 0; c < 2; ++c) {
      jac(c, c) = 1.0;
      jac(2 * d + c, 2 * (N - 1) + c) = 1.0;
    }
  SmallVector bf(nf), K(nf);
  for (int j = 0; j < N; ++j) {
    bernstein(d, t_[j], b, db);
    if (nf == 0) break;
    for (int m = 0; m < nf; ++m) bf(m) = b[off + m];
    K = llt.solve(bf);
    for (int m = 0; m < nf; ++m)
      for (int c = 0; c < 2; ++c) {
        const int row = 2 * (off + m) + c;
        jac(row, 2 * j + c) += K(m);
        if (fixed_ends_) {
          jac(row, c) -= K(m) * b[0];
          jac(row, 2 * (N - 1) + c) -= K(m) * b[d];
        }
      }
    if (!chord) continue;
    // ∂P_fitted/∂t_j = M⁻¹ (b'_fitted r_jᵀ − b_fitted (B'(t_j) P)ᵀ), kept for the suffix sums.
    Eigen::Vector2d fit = Eigen::Vector2d::Zero(), slope = Eigen::Vector2d::Zero();
    for (int m = 0; m < q; ++m) {
      fit += b[m] * P.row(m).transpose();
      slope += db[m] * P.row(m).transpose();
    }
    const Eigen::Vector2d r = pt(j) - fit;
    Points rhs_t(nf, 2);
    for (int m = 0; m < nf; ++m) rhs_t.row(m) = (db[off + m] * r - b[off + m] * slope).transpose();
    const Points g = llt.solve(rhs_t);
    for (int m = 0; m < nf; ++m)
      for (int c = 0; c < 2; ++c) G_[(static_cast<std::size_t>(j) * kMax + m) * 2 + c] = g(m, c);
  }
  if (chord && nf > 0) add_chord_terms(s, nf, total, jac);
  return degenerate ? FeatureStatus::Degenerate : FeatureStatus::Ok;
}

}  // namespace softservo::features
