// sim/silhouette.hpp — the true outline of the body in the image: the outer
// boundary of the region the renderer fills with the body (before anything
// in front of it: grippers, fixtures), as an exact polygon.
//
// The renderer draws every camera-facing triangle of the boundary mesh (two
// per boundary quad, split as it splits them), so the body's image is the
// union of those triangles' projections. On a closed surface that union's
// boundary lies on the silhouette edges — edges between a camera-facing and
// a turned-away triangle — so: project the silhouette edges, split them
// where they cross, keep the pieces with the body's image on exactly one
// side (tested just off each piece's middle against the facing
// triangles), chain them into loops and return the loop of largest area,
// counter-clockwise on screen (outline_geometry.hpp). With lens distortion
// the polygon is subdivided to 1 px pieces and distorted point by point.
//
// Cost: O(E² + S·T) for E silhouette edges, S pieces and T facing
// triangles — ~1 ms for the shipped meshes; meant for tests, the
// `sim.outline` ground-truth tracker and tools, not for the renderer.
#pragma once

#include "sim/body.hpp"
#include "sim/camera_model.hpp"

#include "outline_geometry.hpp"

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

namespace softservo::sim {

class Silhouette {
 public:
  // The outer boundary of the projected body (pixels, distortion applied).
  // False when no triangle faces the camera.
  bool compute(const ElasticBody& body, const PinholeCamera& camera, softservo::outline::Points& out);

 private:
  struct Piece {
    int a, b;  // point ids
  };
  // The steps of compute, in order.
  void project_nodes(const ElasticBody& body, const PinholeCamera& camera);
  bool find_silhouette_edges(const ElasticBody& body, const PinholeCamera& camera);  // false: none faces
  void split_at_crossings();
  void keep_boundary_pieces();
  bool largest_loop(softservo::outline::Points& out);  // false: no closed loop
  void distort(const PinholeCamera& camera, softservo::outline::Points& out);

  softservo::outline::Points px_;                          // projected nodes, then crossing points
  std::vector<double> depth_;                              // nodes' depth in the camera
  std::vector<std::array<int, 3>> front_;                  // facing triangles (node ids)
  std::vector<std::pair<long, int>> edges_;                // (edge key, +1 facing / -1 turned away), sorted
  std::vector<std::pair<int, int>> silhouette_;            // node pairs
  std::vector<std::vector<std::pair<double, int>>> cuts_;  // per silhouette edge: (parameter, point id)
  std::vector<Piece> pieces_;
  std::vector<std::uint8_t> used_;
  softservo::outline::Points loop_;
};

}  // namespace softservo::sim
