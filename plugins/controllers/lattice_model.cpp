#include "controllers/lattice_model.hpp"

#include <softservo/error.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <string>

namespace softservo::controllers {

namespace {

void add_spring(Matrix& K, int a, int b, const Eigen::Vector2d& pa, const Eigen::Vector2d& pb, double k) {
  const Eigen::Vector2d n = (pb - pa).normalized();
  const Eigen::Matrix2d block = k * n * n.transpose();
  K.block<2, 2>(2 * a, 2 * a) += block;
  K.block<2, 2>(2 * b, 2 * b) += block;
  K.block<2, 2>(2 * a, 2 * b) -= block;
  K.block<2, 2>(2 * b, 2 * a) -= block;
}

bool contains(const std::vector<int>& v, int x) { return std::find(v.begin(), v.end(), x) != v.end(); }

}  // namespace

LatticeModel::LatticeModel(const LatticeSpec& spec) : spec_(spec) {
  const int R = spec.rows, C = spec.columns, N = R * C;
  if (R < 2 || C < 2) throw Error("lattice needs at least 2×2 nodes");
  for (const auto* list : {&spec.fixed, &spec.grasped, &spec.positioned})
    for (int n : *list)
      if (n < 0 || n >= N)
        throw Error("lattice node " + std::to_string(n) + " out of range 0.." + std::to_string(N - 1));
  for (int g : spec.grasped)
    if (contains(spec.fixed, g)) throw Error("lattice node " + std::to_string(g) + " is both fixed and grasped");
  if (spec.grasped.empty() || spec.positioned.empty()) throw Error("lattice needs grasped and positioned nodes");

  auto pos = [&](int node) {
    const int row = node / C, col = node % C;  // row-major node numbering
    return Eigen::Vector2d(col * spec.spacing, row * spec.spacing);
  };
  Matrix K = Matrix::Zero(2 * N, 2 * N);
  for (int r = 0; r < R; ++r)
    for (int c = 0; c < C; ++c) {
      const int n = r * C + c;
      if (c + 1 < C) add_spring(K, n, n + 1, pos(n), pos(n + 1), spec.edge_stiffness);
      if (r + 1 < R) add_spring(K, n, n + C, pos(n), pos(n + C), spec.edge_stiffness);
      if (c + 1 < C && r + 1 < R) {
        add_spring(K, n, n + C + 1, pos(n), pos(n + C + 1), spec.diagonal_stiffness);
        add_spring(K, n + 1, n + C, pos(n + 1), pos(n + C), spec.diagonal_stiffness);
      }
    }

  std::vector<int> free_nodes;
  for (int n = 0; n < N; ++n)
    if (!contains(spec.fixed, n) && !contains(spec.grasped, n)) free_nodes.push_back(n);
  const int F = static_cast<int>(free_nodes.size()), G = static_cast<int>(spec.grasped.size());

  // δ(all nodes) / δ(grasped): identity on grasped nodes, 0 on fixed, −K_FF⁻¹K_FG on free
  Matrix D = Matrix::Zero(2 * N, 2 * G);
  for (int j = 0; j < G; ++j) D.block<2, 2>(2 * spec.grasped[j], 2 * j).setIdentity();
  if (F > 0) {
    Matrix KFF(2 * F, 2 * F), KFG(2 * F, 2 * G);
    for (int i = 0; i < F; ++i) {
      for (int j = 0; j < F; ++j) KFF.block<2, 2>(2 * i, 2 * j) = K.block<2, 2>(2 * free_nodes[i], 2 * free_nodes[j]);
      for (int j = 0; j < G; ++j) KFG.block<2, 2>(2 * i, 2 * j) = K.block<2, 2>(2 * free_nodes[i], 2 * spec.grasped[j]);
    }
    Eigen::FullPivLU<Matrix> lu(KFF);
    if (lu.rank() < 2 * F) throw Error("lattice: some free nodes are not held by springs (singular stiffness)");
    const Matrix DF = -lu.solve(KFG);
    for (int i = 0; i < F; ++i) D.block(2 * free_nodes[i], 0, 2, 2 * G) = DF.block(2 * i, 0, 2, 2 * G);
  }
  jacobian_.resize(2 * static_cast<int>(spec.positioned.size()), 2 * G);
  for (std::size_t i = 0; i < spec.positioned.size(); ++i)
    jacobian_.block(2 * i, 0, 2, 2 * G) = D.block(2 * spec.positioned[i], 0, 2, 2 * G);
}

}  // namespace softservo::controllers
