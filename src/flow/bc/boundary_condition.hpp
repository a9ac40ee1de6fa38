// Boundary conditions of the Euler solver, one file each, registered by name:
// slip_wall (moving wall: zero normal velocity relative to the wall), symmetry,
// farfield (characteristic / Riemann-invariant treatment, subsonic and supersonic),
// supersonic_inflow (free stream imposed) and supersonic_outflow (all extrapolated).
// Each gives the ghost state seen from the face (used by the gradients and, except on
// walls, by the numerical flux); walls give their pressure flux directly.
#pragma once

#include "flow/flux/flux.hpp"

#include <string>

namespace spinflex {

enum class BoundaryKind { slip_wall, symmetry, farfield, supersonic_inflow, supersonic_outflow };

BoundaryKind boundary_kind_from_name(const std::string& name);
std::string name(BoundaryKind kind);

Primitive slip_wall_ghost(const Primitive& interior, const Vec3& normal, double grid_speed);
FlowVector slip_wall_flux(const Primitive& interior, const Vec3& normal, double grid_speed);
Primitive symmetry_ghost(const Primitive& interior, const Vec3& normal);
FlowVector symmetry_flux(const Primitive& interior, const Vec3& normal);
Primitive farfield_ghost(const Primitive& interior, const Primitive& freestream, const Vec3& normal,
                         double grid_speed, const GasModel& gas);
Primitive supersonic_inflow_ghost(const Primitive& freestream);
Primitive supersonic_outflow_ghost(const Primitive& interior);

// The ghost state of any kind.
Primitive ghost_state(BoundaryKind kind, const Primitive& interior, const Primitive& freestream,
                      const Vec3& normal, double grid_speed, const GasModel& gas);
// The flux through a boundary face per unit area (face_state: the reconstructed interior
// state at the face).
FlowVector boundary_flux(BoundaryKind kind, const Primitive& face_state,
                         const Primitive& freestream, const Vec3& normal, double grid_speed,
                         NumericalFlux flux, const GasModel& gas);

} // namespace spinflex
