#include "estimators/identification_recorder.hpp"

#include <softservo/angles.hpp>

#include <cmath>

namespace softservo::estimators {

IdentificationRecorder::IdentificationRecorder(int m, const Vector& amplitude, double frequency_hz, double duration_s,
                                               double period)
    : motion_(amplitude, frequency_hz) {
  const auto capacity = static_cast<Eigen::Index>(std::ceil(duration_s / period)) + 16;
  xs_.resize(amplitude.size(), capacity);
  etas_.resize(m, capacity);
}

void IdentificationRecorder::start(VectorCRef eta0, VectorCRef x0) {
  count_ = 0;
  t0_ = -1.0;
  if (eta0.allFinite() && x0.allFinite()) {
    xs_.col(0) = x0;
    etas_.col(0) = eta0;
    count_ = 1;
  }
}

void IdentificationRecorder::record(const EstimatorInput& in) {
  if (t0_ < 0.0) t0_ = in.t;
  t_ = in.t;
  if (count_ >= xs_.cols() || !in.x.allFinite() || !in.eta.allFinite()) return;
  xs_.col(count_) = in.x;
  etas_.col(count_) = in.eta;
  if (count_ > 0)
    for (Eigen::Index i = 0; i < periods_.size() && i < in.eta.size(); ++i)
      if (periods_(i) > 0.0)
        etas_(i, count_) = etas_(i, count_ - 1) + wrapped_difference(in.eta(i), etas_(i, count_ - 1), periods_(i));
  ++count_;
}

void IdentificationRecorder::velocity(VectorRef u) const { motion_.velocity(t0_ < 0.0 ? 0.0 : t_ - t0_, u); }

IdentificationData IdentificationRecorder::data() const {
  IdentificationData d;
  for (int k = 0; k < count_; ++k) d.add(xs_.col(k), etas_.col(k));
  return d;
}

}  // namespace softservo::estimators
