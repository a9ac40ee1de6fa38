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

// venkatakrishnan: epsilon^2 = (K h)^3 times the variable's free-stream scale squared
// (h = V^(1/3)); venkatakrishnan_wang: epsilon = K (largest - least value of the variable
// over the whole domain) (Wang's modification, as SU2's VENKATAKRISHNAN_WANG): independent
// of the cell size, so tiny cells (fin edges) do not limit round-off-sized extrema.
enum class Limiter { venkatakrishnan, venkatakrishnan_wang, barth_jespersen, none };
Limiter limiter_from_name(const std::string& name);

// The members of each owned cell's stencil (CSR): the cells sharing a node with it
// (member >= 0) and its boundary faces (member = -1 - b for boundary face b, whose ghost
// state sits at the face centroid). The topology is built once; the coefficients c_m =
// M^-1 w_m d_m (M = sum w d d^T, w = 1/|d|^2, d from the cell centroid to the member),
// 3 per member, whenever the geometry changes: the gradient is sum c_m (q_m - q_c).
// Stored as float (12 bytes per member, about 69 per cell on the missile mesh): the gradient
// is then exact to 1e-7 relative, far below the discretisation error, and the stencil
// pass, the most expensive of a residual, reads half the bytes.
struct GradientStencil {
    std::vector<Index> offsets{0}, members;
    std::vector<float> coefficients;
};
GradientStencil node_stencil(const Mesh& mesh);
void compute_least_squares_coefficients(const Mesh& mesh, GradientStencil& stencil);

// (K h)^3 of each owned cell, h = V^(1/3): Venkatakrishnan's epsilon^2 over the squared
// reference value of a variable. Geometry only; recomputed when the mesh moves.
std::vector<double> venkatakrishnan_scales(const Mesh& mesh, double venkatakrishnan_k);

// Primitive variables as 5 doubles per cell: rho, u, v, w, p.
// gradients: 15 doubles per cell (variable-major: d/dx, d/dy, d/dz of each variable).
// bounds (when not null): the least and largest value of each variable over the cell
// and its stencil, 10 doubles per owned cell (min[5], max[5]) -- what the limiter
// needs, gathered in the same pass over the stencil.
void least_squares_gradients(const Mesh& mesh, const GradientStencil& stencil,
                             const std::vector<double>& primitives,
                             const std::vector<double>& boundary_ghosts,
                             std::vector<double>& gradients, std::vector<double>* bounds);

// Limits the gradients of the owned cells in place, from the bounds of
// least_squares_gradients (or the frozen factors when use_frozen).
void limit_gradients(const Mesh& mesh, Limiter limiter, const std::vector<double>& scales,
                     const double* reference_values, const std::vector<double>& primitives,
                     const std::vector<double>& bounds, std::vector<double>& gradients,
                     std::vector<double>* frozen_factors, bool use_frozen);

} // namespace spinflex
