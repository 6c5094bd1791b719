// Grasp regions: faces and edges of the block, their names and nodes.
#include "sim/grasp_region.hpp"

#include <algorithm>
#include <iterator>
#include <stdexcept>

namespace softservo::sim {

GraspRegion::GraspRegion(Face a, Face b) {
  if (face_axis(a) == face_axis(b))
    throw std::invalid_argument(std::string("grasp edge ") + face_name(a) + face_name(b) +
                                ": the two faces must have different axes");
  face = face_axis(a) < face_axis(b) ? a : b;
  edge_with = face_axis(a) < face_axis(b) ? b : a;
}

Eigen::Vector3d GraspRegion::outward() const {
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  n[face_axis(face)] = face_is_max(face) ? 1 : -1;
  if (edge_with) n[face_axis(*edge_with)] = face_is_max(*edge_with) ? 1 : -1;
  return n.normalized();
}

int GraspRegion::jaw_axis() const {
  if (!edge_with) return face_axis(face) == 2 ? 1 : 2;
  return 3 - face_axis(face) - face_axis(*edge_with);
}

const std::vector<std::string>& grasp_region_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    n.reserve(2 * kFaceCount);
    for (int f = 0; f < kFaceCount; ++f) n.emplace_back(face_name(static_cast<Face>(f)));
    for (int a = 0; a < kFaceCount; ++a)
      for (int b = 0; b < kFaceCount; ++b)
        if (face_axis(static_cast<Face>(a)) < face_axis(static_cast<Face>(b)))
          n.push_back(std::string(face_name(static_cast<Face>(a))) + face_name(static_cast<Face>(b)));
    return n;
  }();
  return names;
}

GraspRegion parse_grasp_region(const std::string& name) {
  try {
    if (name.size() == 2) return GraspRegion(parse_face(name));
    if (name.size() == 4) {
      GraspRegion r(parse_face(name.substr(0, 2)), parse_face(name.substr(2, 2)));
      if (grasp_region_name(r) == name) return r;
    }
  } catch (const std::invalid_argument&) {
  }
  throw std::invalid_argument("unknown grasp region '" + name +
                              "' (expected a face x-, x+, y-, y+, z-, z+ or an edge of two faces in axis order, "
                              "e.g. x-y+, x+z-, y-z+)");
}

std::string grasp_region_name(const GraspRegion& r) {
  std::string n = face_name(r.face);
  if (r.edge_with) n += face_name(*r.edge_with);
  return n;
}

std::vector<int> select_region(const BlockMesh& mesh, const GraspRegion& r, double depth) {
  std::vector<int> a = mesh.select(r.face, depth);
  if (!r.edge_with) return a;
  std::vector<int> b = mesh.select(*r.edge_with, depth), both;
  std::sort(a.begin(), a.end());
  std::sort(b.begin(), b.end());
  std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(both));
  return both;
}

}  // namespace softservo::sim
