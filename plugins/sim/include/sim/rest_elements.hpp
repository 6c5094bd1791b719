// sim/rest_elements.hpp — the rest state of every element of a mesh, for
// either element type: what the body builds its solver from, and what the
// mechanics tests build theirs from.
#pragma once

#include "sim/mesh.hpp"
#include "sim/tet10.hpp"

#include <array>
#include <cstddef>
#include <vector>

namespace softservo::sim {

// Rest::make(nodes, corners) of each element of `elements` (a BlockMesh's
// tets() for TetRest, tets10() for Tet10Rest): its first four nodes are the
// corners.
template <class Rest, std::size_t K>
std::vector<Rest> rest_elements(const BlockMesh& mesh, const std::vector<std::array<int, K>>& elements) {
  std::vector<Rest> out;
  out.reserve(elements.size());
  for (const auto& t : elements) {
    std::array<Eigen::Vector3d, 4> X;
    for (int a = 0; a < 4; ++a) X[a] = mesh.rest()[t[a]];
    out.push_back(Rest::make(t, X));
  }
  return out;
}

}  // namespace softservo::sim
