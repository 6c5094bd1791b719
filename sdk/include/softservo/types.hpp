// softservo/types.hpp — the data that flows through the loop.
//
// Notation follows the paper: x ∈ R^m (stacked constrained end-effector
// coordinates), s ∈ R^{2k} (k tracked image points, (u, v) pairs, pixels),
// η ∈ R^m (deformation features), Â ∈ R^{m×m} (estimated deformation Jacobian).
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace softservo {

using Vector = Eigen::VectorXd;
using Matrix = Eigen::MatrixXd;
// Views used on interfaces so callers can pass blocks of larger buffers
// without copies or allocation.
using VectorRef = Eigen::Ref<Vector>;
using VectorCRef = Eigen::Ref<const Vector>;
using MatrixRef = Eigen::Ref<Matrix>;
using MatrixCRef = Eigen::Ref<const Matrix>;

// An empty (0-size) matrix and vector, the defaults of optional inputs.
const Matrix& empty_matrix();
const Vector& empty_vector();

// k image points with a validity flag each. `uv` holds (u0, v0, u1, v1, ...).
// A point that is not valid has unspecified coordinates; nothing downstream
// may use them (the host never feeds an invalid point to a feature).
struct PointSet {
  Vector uv;                        // 2k
  std::vector<std::uint8_t> valid;  // k, 1 = valid

  PointSet() = default;
  explicit PointSet(int k) : uv(Vector::Zero(2 * k)), valid(static_cast<std::size_t>(k), 1) {}
  int size() const { return static_cast<int>(valid.size()); }
  void resize(int k) {
    uv.setZero(2 * k);
    valid.assign(static_cast<std::size_t>(k), 1);
  }
  bool all_valid() const {
    for (auto v : valid)
      if (!v) return false;
    return true;
  }
};

// Outcome of an operation that may refuse without being exceptional (a robot
// refusing a command, a camera with no frame). The ok path never allocates.
class Status {
 public:
  Status() = default;
  static Status ok() { return Status(); }
  static Status fault(std::string why) { return Status(std::move(why)); }
  bool is_ok() const { return !failed_; }
  explicit operator bool() const { return !failed_; }
  const std::string& message() const { return message_; }

 private:
  explicit Status(std::string why) : failed_(true), message_(std::move(why)) {}
  bool failed_ = false;
  std::string message_;
};

}  // namespace softservo
