#include "estimators/polynomial_regressor.hpp"

#include <softservo/error.hpp>

#include <string>

namespace softservo::estimators {

PolynomialRegressor::PolynomialRegressor(std::vector<std::vector<int>> degrees) : degrees_(std::move(degrees)) {
  m_ = static_cast<int>(degrees_.size());
  if (m_ == 0) throw Error("regressor degrees must not be empty");
  n_ = static_cast<int>(degrees_[0].size());
  offset_.resize(m_);
  for (int i = 0; i < m_; ++i) {
    if (static_cast<int>(degrees_[i].size()) != n_ || n_ == 0)
      throw Error("regressor degrees must be m × n, every row one entry per x coordinate; row " + std::to_string(i) +
                  " has " + std::to_string(degrees_[i].size()) + " entries, row 0 " + std::to_string(n_));
    offset_[i] = l_;
    l_ += 1;  // constant term
    for (int d : degrees_[i]) {
      if (d < 0 || d > 12) throw Error("regressor degrees must be in 0..12, got " + std::to_string(d));
      l_ += d;
    }
  }
}

void PolynomialRegressor::regressor(VectorCRef x, MatrixRef W) const {
  W.setZero();
  for (int i = 0; i < m_; ++i) {
    int k = offset_[i];
    W(i, k++) = 1.0;
    for (int j = 0; j < n_; ++j) {
      double power = 1.0;
      for (int d = 1; d <= degrees_[i][j]; ++d) {
        power *= x(j);
        W(i, k++) = power;
      }
    }
  }
}

void PolynomialRegressor::predict(VectorCRef x, VectorCRef b, VectorRef eta) const {
  for (int i = 0; i < m_; ++i) {
    int k = offset_[i];
    double value = b(k++);
    for (int j = 0; j < n_; ++j) {
      double power = 1.0;
      for (int d = 1; d <= degrees_[i][j]; ++d) {
        power *= x(j);
        value += b(k++) * power;
      }
    }
    eta(i) = value;
  }
}

void PolynomialRegressor::jacobian(VectorCRef x, VectorCRef b, MatrixRef A) const {
  for (int i = 0; i < m_; ++i) {
    int k = offset_[i] + 1;
    for (int j = 0; j < n_; ++j) {
      double sum = 0.0, power = 1.0;  // power = x_j^{d−1}
      for (int d = 1; d <= degrees_[i][j]; ++d) {
        sum += d * b(k++) * power;
        power *= x(j);
      }
      A(i, j) = sum;
    }
  }
}

}  // namespace softservo::estimators
