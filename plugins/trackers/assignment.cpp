#include "assignment.hpp"

#include <limits>

namespace softservo::trackers {

void Assignment::reserve(int rows, int cols) {
  (void)rows;
  const auto n = static_cast<std::size_t>(cols) + 1;
  u_.reserve(n), v_.reserve(n), minv_.reserve(n), p_.reserve(n), way_.reserve(n), used_.reserve(n);
}

// The classic potentials formulation: rows are added one at a time and an
// augmenting path of reduced-cost-zero edges is grown from each (1-based
// indices, column 0 is the virtual start).
double Assignment::solve(const double* cost, int n, int m, int* row_to_col) {
  const double inf = std::numeric_limits<double>::infinity();
  u_.assign(n + 1, 0.0);
  v_.assign(m + 1, 0.0);
  p_.assign(m + 1, 0);
  way_.assign(m + 1, 0);
  for (int i = 1; i <= n; ++i) {
    p_[0] = i;
    int j0 = 0;
    minv_.assign(m + 1, inf);
    used_.assign(m + 1, 0);
    do {
      used_[j0] = 1;
      const int i0 = p_[j0];
      double delta = inf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        if (used_[j]) continue;
        const double cur = cost[(i0 - 1) * m + (j - 1)] - u_[i0] - v_[j];
        if (cur < minv_[j]) minv_[j] = cur, way_[j] = j0;
        if (minv_[j] < delta) delta = minv_[j], j1 = j;
      }
      for (int j = 0; j <= m; ++j) {
        if (used_[j])
          u_[p_[j]] += delta, v_[j] -= delta;
        else
          minv_[j] -= delta;
      }
      j0 = j1;
    } while (p_[j0] != 0);
    do {
      const int j1 = way_[j0];
      p_[j0] = p_[j1];
      j0 = j1;
    } while (j0);
  }
  double total = 0;
  for (int j = 1; j <= m; ++j)
    if (p_[j]) row_to_col[p_[j] - 1] = j - 1, total += cost[(p_[j] - 1) * m + (j - 1)];
  return total;
}

}  // namespace softservo::trackers
