#include "estimators/ensemble_estimator.hpp"

#include "estimators/broyden_estimator.hpp"
#include "estimators/rls_estimator.hpp"
#include "estimators/sliding_window_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <set>

namespace softservo::estimators {

namespace {

const std::vector<std::string>& member_kinds() {
  static const std::vector<std::string> kinds{"broyden", "rls", "sliding_window"};
  return kinds;
}

std::vector<ParamSpec> member_params(const std::string& kind) {
  if (kind == "broyden") return BroydenEstimator::params();
  if (kind == "rls") return RlsEstimator::params();
  return SlidingWindowEstimator::params();
}

std::unique_ptr<OnlineEstimator> make_member(const std::string& kind, const Context& ctx) {
  if (kind == "broyden") return std::make_unique<BroydenEstimator>(ctx);
  if (kind == "rls") return std::make_unique<RlsEstimator>(ctx);
  return std::make_unique<SlidingWindowEstimator>(ctx);
}

}  // namespace

// The ensemble's own keys; the members' follow them in params().
struct EnsembleOptions {
  Strings members;
  double error_window = 0.0;
  double switch_margin = 0.0;
  static const SettingsSpec<EnsembleOptions>& spec();
};

const SettingsSpec<EnsembleOptions>& EnsembleOptions::spec() {
  using S = EnsembleOptions;
  static const auto spec = [] {
    SettingsSpec<S> s;
    s.field("members", &S::members)
        .def(Strings{"broyden", "rls", "sliding_window"})
        .one_of(member_kinds())
        .doc("the online estimators to run side by side, each with the parameters below it declares");
    s.field("error_window", &S::error_window)
        .def(0.5)
        .range_open_closed(0.0, 3600.0)
        .unit("s")
        .doc("time constant of the average of each member's prediction error ‖z − η̇‖");
    s.field("switch_margin", &S::switch_margin)
        .def(0.8)
        .range_open_closed(0.0, 1.0)
        .doc(
            "switch to another member only when its average error is below this fraction of the "
            "current one's");
    return s;
  }();
  return spec;
}

std::vector<ParamSpec> EnsembleEstimator::params() {
  std::vector<ParamSpec> specs = EnsembleOptions::spec().params();
  std::set<std::string> seen;
  for (const auto& s : specs) seen.insert(s.name());
  for (const auto& kind : member_kinds())
    for (auto& s : member_params(kind))
      if (seen.insert(s.name()).second) specs.push_back(std::move(s));
  return specs;
}

EnsembleEstimator::EnsembleEstimator(const Context& ctx) {
  const auto options = ctx.params.as<EnsembleOptions>();
  window_s_ = options.error_window;
  margin_ = options.switch_margin;
  names_ = options.members;
  if (names_.empty()) throw ConfigError("members", "ensemble needs at least one member, e.g. [\"broyden\", \"rls\"]");
  for (const auto& kind : names_) {
    // Every member reads the keys it declares from the ensemble's own
    // Context (its table holds the union of theirs): one [estimator] table
    // configures them all, and no copy of the parameters is made.
    members_.push_back(make_member(kind, ctx));
    member_log_size_.push_back(static_cast<int>(members_.back()->log_columns().size()));
  }
  average_.assign(members_.size(), 0.0);
  scratch_u_ = Vector::Zero(ctx.robot_coordinates());  // an exploration command: one per robot coordinate
}

void EnsembleEstimator::reset(VectorCRef eta0, VectorCRef x0) {
  for (auto& m : members_) m->reset(eta0, x0);
  std::fill(average_.begin(), average_.end(), 0.0);
  current_ = 0;
  primed_ = false;
}

void EnsembleEstimator::update(const EstimatorInput& in) {
  for (auto& m : members_) m->update(in);
  const double w = in.dt > 0.0 ? 1.0 - std::exp(-in.dt / window_s_) : 1.0;
  for (std::size_t i = 0; i < members_.size(); ++i) {
    const double e = members_[i]->flow_error();
    if (!std::isfinite(e)) continue;
    average_[i] = primed_ ? average_[i] + w * (e - average_[i]) : e;
  }
  primed_ = true;
  if (members_.front()->exploring(scratch_u_)) return;
  int best = current_;
  for (std::size_t i = 0; i < members_.size(); ++i)
    if (average_[i] < average_[static_cast<std::size_t>(best)]) best = static_cast<int>(i);
  if (best != current_ &&
      average_[static_cast<std::size_t>(best)] < margin_ * average_[static_cast<std::size_t>(current_)])
    current_ = best;
}

std::vector<std::string> EnsembleEstimator::log_columns() const {
  std::vector<std::string> cols{"member"};
  for (const auto& n : names_) cols.push_back("error_" + n);
  for (std::size_t i = 0; i < members_.size(); ++i)
    for (const auto& c : members_[i]->log_columns()) cols.push_back(names_[i] + "_" + c);
  return cols;
}

void EnsembleEstimator::log_values(VectorRef out) const {
  Eigen::Index k = 0;
  out(k++) = current_;
  for (double a : average_) out(k++) = a;
  for (std::size_t i = 0; i < members_.size(); ++i) {
    const int n = member_log_size_[i];
    members_[i]->log_values(out.segment(k, n));
    k += n;
  }
}

}  // namespace softservo::estimators
