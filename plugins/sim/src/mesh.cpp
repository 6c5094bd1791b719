// Structured block mesh: nodes, Kuhn-split tetrahedra, boundary quads.
#include "sim/mesh.hpp"

#include "sim/tet10.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace softservo::sim {

Face parse_face(const std::string& name) {
  static const char* names[kFaceCount] = {"x-", "x+", "y-", "y+", "z-", "z+"};
  for (int i = 0; i < kFaceCount; ++i)
    if (name == names[i]) return static_cast<Face>(i);
  throw std::invalid_argument("unknown face '" + name + "' (expected x-, x+, y-, y+, z- or z+)");
}

const char* face_name(Face f) {
  static const char* names[kFaceCount] = {"x-", "x+", "y-", "y+", "z-", "z+"};
  return names[static_cast<int>(f)];
}

ElementType parse_element(const std::string& name) {
  if (name == "tet4") return ElementType::Tet4;
  if (name == "tet10") return ElementType::Tet10;
  throw std::invalid_argument("unknown element '" + name + "' (expected tet4 or tet10)");
}

const char* element_name(ElementType e) { return e == ElementType::Tet10 ? "tet10" : "tet4"; }

std::array<int, 2> face_plane_axes(Face f) {
  switch (face_axis(f)) {
    case 0:
      return {1, 2};
    case 1:
      return {0, 2};
    default:
      return {0, 1};
  }
}

namespace {
long edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return static_cast<long>(a) * (1L << 31) + b;
}
}  // namespace

BlockMesh::BlockMesh(const Eigen::Vector3d& origin, const Eigen::Vector3d& size, std::array<int, 3> cells,
                     ElementType element)
    : origin_(origin), size_(size), cells_(cells), element_(element) {
  for (int a = 0; a < 3; ++a) {
    if (!(size[a] > 0)) throw std::invalid_argument("block size must be positive");
    if (cells[a] < 1) throw std::invalid_argument("cell counts must be >= 1");
  }
  const int nx = cells[0], ny = cells[1], nz = cells[2];
  rest_.reserve(static_cast<std::size_t>(nx + 1) * (ny + 1) * (nz + 1));
  for (int k = 0; k <= nz; ++k)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i)
        rest_.emplace_back(origin.x() + size.x() * i / nx, origin.y() + size.y() * j / ny,
                           origin.z() + size.z() * k / nz);

  // Kuhn split: for each permutation (a, b, c) of the axes, the path
  // v0 -> v0+e_a -> v0+e_a+e_b -> v0+e_a+e_b+e_c is one tetrahedron.
  static const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  tets_.reserve(std::size_t{6} * nx * ny * nz);
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
        for (const auto& p : perms) {
          std::array<int, 3> g{i, j, k};
          std::array<int, 4> t;
          t[0] = node(g[0], g[1], g[2]);
          for (int s = 0; s < 3; ++s) {
            ++g[p[s]];
            t[s + 1] = node(g[0], g[1], g[2]);
          }
          const Eigen::Vector3d e1 = rest_[t[1]] - rest_[t[0]], e2 = rest_[t[2]] - rest_[t[0]],
                                e3 = rest_[t[3]] - rest_[t[0]];
          if (e1.cross(e2).dot(e3) < 0) std::swap(t[2], t[3]);
          tets_.push_back(t);
        }

  corner_nodes_ = node_count();
  if (element == ElementType::Tet10) {
    // One mid-edge node per mesh edge, shared by every tet around the edge.
    for (const auto& t : tets_)
      for (const auto& e : kTet10Edges) midedge_.emplace_back(edge_key(t[e[0]], t[e[1]]), -1);
    std::sort(midedge_.begin(), midedge_.end());
    midedge_.erase(std::unique(midedge_.begin(), midedge_.end()), midedge_.end());
    for (auto& [key, n] : midedge_) {
      const int a = static_cast<int>(key >> 31), b = static_cast<int>(key & ((1L << 31) - 1));
      n = node_count();
      rest_.emplace_back(0.5 * (rest_[a] + rest_[b]));
    }
    tets10_.reserve(tets_.size());
    for (const auto& t : tets_) {
      std::array<int, 10> q{t[0], t[1], t[2], t[3]};
      for (int e = 0; e < 6; ++e) q[4 + e] = midedge_node(t[kTet10Edges[e][0]], t[kTet10Edges[e][1]]);
      tets10_.push_back(q);
    }
  }

  // Boundary quads, oriented counter-clockwise seen from outside.
  auto add_quad = [&](Face f, int n0, int n1, int n2, int n3) {
    Eigen::Vector3d normal = Eigen::Vector3d::Zero();
    normal[face_axis(f)] = face_is_max(f) ? 1.0 : -1.0;
    const Eigen::Vector3d c = (rest_[n1] - rest_[n0]).cross(rest_[n2] - rest_[n0]);
    if (c.dot(normal) < 0)
      boundary_.push_back({f, {n0, n3, n2, n1}});
    else
      boundary_.push_back({f, {n0, n1, n2, n3}});
  };
  for (int side = 0; side < 2; ++side) {
    const int i = side ? nx : 0, j = side ? ny : 0, k = side ? nz : 0;
    for (int b = 0; b < nz; ++b)
      for (int a = 0; a < ny; ++a)
        add_quad(side ? Face::XPlus : Face::XMinus, node(i, a, b), node(i, a + 1, b), node(i, a + 1, b + 1),
                 node(i, a, b + 1));
    for (int b = 0; b < nz; ++b)
      for (int a = 0; a < nx; ++a)
        add_quad(side ? Face::YPlus : Face::YMinus, node(a, j, b), node(a + 1, j, b), node(a + 1, j, b + 1),
                 node(a, j, b + 1));
    for (int b = 0; b < ny; ++b)
      for (int a = 0; a < nx; ++a)
        add_quad(side ? Face::ZPlus : Face::ZMinus, node(a, b, k), node(a + 1, b, k), node(a + 1, b + 1, k),
                 node(a, b + 1, k));
  }
}

int BlockMesh::midedge_node(int a, int b) const {
  const long key = edge_key(a, b);
  const auto it = std::lower_bound(midedge_.begin(), midedge_.end(), std::make_pair(key, -1));
  return it != midedge_.end() && it->first == key ? it->second : -1;
}

double BlockMesh::min_cell_size() const {
  double h = size_.x() / cells_[0];
  h = std::min(h, size_.y() / cells_[1]);
  return std::min(h, size_.z() / cells_[2]);
}

std::vector<int> BlockMesh::select(Face face, double depth) const {
  const int axis = face_axis(face);
  const double plane = origin_[axis] + (face_is_max(face) ? size_[axis] : 0.0);
  const double tol = 1e-9 * size_.maxCoeff();
  std::vector<int> out;
  for (int n = 0; n < node_count(); ++n)
    if (std::abs(rest_[n][axis] - plane) <= depth + tol) out.push_back(n);
  return out;
}

}  // namespace softservo::sim
