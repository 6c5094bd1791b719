// sim/mesh.hpp — the structured tetrahedral mesh of a rectangular block.
//
// The block [origin, origin + size] is cut into nx × ny × nz hexahedral cells;
// each cell is split into 6 tetrahedra along its main diagonal (the Kuhn /
// Freudenthal split, which is conforming across cells of a structured grid).
// The boundary is kept as quads (two triangles each when drawn), tagged by
// the face of the block they lie on, so that texture coordinates and marker
// positions can be given per face.
#pragma once

#include <Eigen/Core>

#include <array>
#include <string>
#include <utility>
#include <vector>

namespace softservo::sim {

// The six faces of a block: x-, x+, y-, y+, z-, z+ (outward normal ±axis).
enum class Face : int { XMinus = 0, XPlus, YMinus, YPlus, ZMinus, ZPlus };
inline constexpr int kFaceCount = 6;

// "x-" -> Face::XMinus, ...; throws std::invalid_argument otherwise.
Face parse_face(const std::string& name);
const char* face_name(Face f);
// The axis normal to the face (0, 1, 2) and whether it is the max side.
inline int face_axis(Face f) { return static_cast<int>(f) / 2; }
inline bool face_is_max(Face f) { return static_cast<int>(f) % 2 == 1; }
// The two in-plane axes (a, b) of a face, in the order used for its texture
// and for marker coordinates: x faces (y, z), y faces (x, z), z faces (x, y).
std::array<int, 2> face_plane_axes(Face f);

// Linear (4-node) or quadratic (10-node, sim/tet10.hpp) tetrahedra.
enum class ElementType : int { Tet4 = 0, Tet10 };
// "tet4" / "tet10"; throws std::invalid_argument otherwise.
ElementType parse_element(const std::string& name);
const char* element_name(ElementType e);

struct BoundaryQuad {
  Face face;
  std::array<int, 4> nodes;  // counter-clockwise seen from outside
};

class BlockMesh {
 public:
  BlockMesh() = default;
  // Throws std::invalid_argument for a non-positive size or cell count.
  // Tet10 adds one node at the midpoint of every mesh edge, after the
  // corner (grid) nodes: nodes 0 … corner_node_count()−1 are the grid, so
  // node(i, j, k), the tets and the boundary quads keep their meaning.
  BlockMesh(const Eigen::Vector3d& origin, const Eigen::Vector3d& size, std::array<int, 3> cells,
            ElementType element = ElementType::Tet4);

  int node_count() const { return static_cast<int>(rest_.size()); }
  int tet_count() const { return static_cast<int>(tets_.size()); }
  const std::vector<Eigen::Vector3d>& rest() const { return rest_; }
  const std::vector<std::array<int, 4>>& tets() const { return tets_; }  // positive volume
  const std::vector<BoundaryQuad>& boundary() const { return boundary_; }
  ElementType element() const { return element_; }
  // Grid nodes (all nodes with Tet4).
  int corner_node_count() const { return corner_nodes_; }
  // Tet10: the 10 nodes of each tet (corners as in tets(), then the mid-edge
  // nodes in sim/tet10.hpp's edge order). Empty with Tet4.
  const std::vector<std::array<int, 10>>& tets10() const { return tets10_; }
  // The mid-edge node between grid nodes a and b, or -1 (no such edge, or Tet4).
  int midedge_node(int a, int b) const;

  const Eigen::Vector3d& origin() const { return origin_; }
  const Eigen::Vector3d& size() const { return size_; }
  const std::array<int, 3>& cells() const { return cells_; }
  // Grid index -> node index.
  int node(int i, int j, int k) const { return i + (cells_[0] + 1) * (j + (cells_[1] + 1) * k); }
  // Smallest cell edge length.
  double min_cell_size() const;

  // Nodes whose distance to the plane of `face` is <= depth (+ a tiny
  // tolerance). depth = 0 selects the face itself.
  std::vector<int> select(Face face, double depth) const;

 private:
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero(), size_ = Eigen::Vector3d::Ones();
  std::array<int, 3> cells_{1, 1, 1};
  std::vector<Eigen::Vector3d> rest_;
  std::vector<std::array<int, 4>> tets_;
  std::vector<BoundaryQuad> boundary_;
  ElementType element_ = ElementType::Tet4;
  int corner_nodes_ = 0;
  std::vector<std::array<int, 10>> tets10_;
  std::vector<std::pair<long, int>> midedge_;  // (edge key, node), sorted by key
};

}  // namespace softservo::sim
