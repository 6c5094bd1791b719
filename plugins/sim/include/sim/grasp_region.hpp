// sim/grasp_region.hpp — the part of the block's boundary a gripper holds:
// a face ("x-": the nodes within grasp_depth of it) or an edge where two
// faces of different axes meet ("x-y+": the nodes within grasp_depth of
// both). On a thin sheet an edge of two side faces is a corner.
#pragma once

#include "sim/mesh.hpp"

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

namespace softservo::sim {

struct GraspRegion {
  Face face = Face::XMinus;
  std::optional<Face> edge_with;  // the second face of an edge (a larger axis than face's)

  GraspRegion() = default;
  GraspRegion(Face f) : face(f) {}  // NOLINT: a face is a region (implicit, as in {Face::XMinus})
  // Throws std::invalid_argument if a and b share an axis.
  GraspRegion(Face a, Face b);

  bool is_edge() const { return edge_with.has_value(); }
  // The outward direction: the face's normal, or the mean of an edge's two.
  Eigen::Vector3d outward() const;
  // The axis along which a gripper's jaws close: across the region (for a
  // face: z, or y on a z face; for an edge: the axis of neither face).
  int jaw_axis() const;
};

// "x-" ... "z+", "x-y-" ... "y+z+" (axes in x, y, z order); throws
// std::invalid_argument naming the accepted forms.
GraspRegion parse_grasp_region(const std::string& name);
std::string grasp_region_name(const GraspRegion& r);
// Every accepted name: the 6 faces, then the 12 edges.
const std::vector<std::string>& grasp_region_names();

// The nodes of the region (sorted).
std::vector<int> select_region(const BlockMesh& mesh, const GraspRegion& r, double depth);

}  // namespace softservo::sim
