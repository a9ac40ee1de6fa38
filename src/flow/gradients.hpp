// Weighted least-squares gradients of the primitive variables on mixed elements and the
// slope limiters of the MUSCL reconstruction: Venkatakrishnan (smooth, default) and
// Barth-Jespersen. The stencil of a cell is every cell sharing a node with it (and, on
// boundary faces, the ghost state at the face centroid), weights 1/|d|^2. The
// distributed mesh's ghost layer holds these node neighbours.
#pragma once

#include "flow/gas.hpp"
#include "mesh/mesh.hpp"

#include <string>
#include <vector>

namespace spinflex {

enum class Limiter { venkatakrishnan, barth_jespersen, none };
Limiter limiter_from_name(const std::string& name);

// Cells sharing a node with each owned cell (CSR), built once.
struct GradientStencil {
    std::vector<Index> offsets{0}, cells;
};
GradientStencil node_stencil(const Mesh& mesh);

// The 3x3 least-squares matrices of the owned cells, inverted (9 values per cell).
std::vector<double> least_squares_matrices(const Mesh& mesh, const GradientStencil& stencil);

// Primitive variables as 5 doubles per cell: rho, u, v, w, p.
// gradients: 15 doubles per cell (variable-major: d/dx, d/dy, d/dz of each variable).
void least_squares_gradients(const Mesh& mesh, const GradientStencil& stencil,
                             const std::vector<double>& inverse_matrices,
                             const std::vector<double>& primitives,
                             const std::vector<double>& boundary_ghosts,
                             std::vector<double>& gradients);

// Limits the gradients of the owned cells in place. epsilon_squared_scale: (K h)^3
// times the squared reference value of each variable (Venkatakrishnan).
void limit_gradients(const Mesh& mesh, const GradientStencil& stencil, Limiter limiter,
                     double venkatakrishnan_k, const double* reference_values,
                     const std::vector<double>& primitives,
                     const std::vector<double>& boundary_ghosts, std::vector<double>& gradients,
                     std::vector<double>* frozen_factors, bool use_frozen);

} // namespace spinflex
