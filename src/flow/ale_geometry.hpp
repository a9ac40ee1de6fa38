// Geometric conservation law for the ALE scheme. Each face's swept volume between two
// node configurations (nodes moving linearly in time) is computed exactly on the face's
// triangles (quadrilaterals: four triangles about the node mean, as in the geometry):
// dV = mean node displacement . (S^n + 4 S^(n+1/2) + S^(n+1)) / 6. The swept volumes of a
// cell's faces add up to its volume change to round-off, so the face grid fluxes
//   BDF1: W = dV^(n+1) / dt,    BDF2: W = (3 dV^(n+1) - dV^n) / (2 dt)
// make a uniform flow an exact solution of the discrete equations on any moving mesh.
#pragma once

#include "mesh/mesh.hpp"

#include <vector>

namespace spinflex {

// Swept volume of every face from old_nodes to new_nodes, positive along the face's
// area vector (owner to neighbour).
std::vector<double> swept_volumes(const Mesh& mesh, const std::vector<Vec3>& old_nodes,
                                  const std::vector<Vec3>& new_nodes);

} // namespace spinflex
