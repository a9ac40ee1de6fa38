#include "flow/bc/boundary_condition.hpp"

#include "core/error.hpp"

namespace spinflex {

BoundaryKind boundary_kind_from_name(const std::string& text) {
    for (BoundaryKind kind :
         {BoundaryKind::slip_wall, BoundaryKind::symmetry, BoundaryKind::farfield,
          BoundaryKind::supersonic_inflow, BoundaryKind::supersonic_outflow})
        if (name(kind) == text) return kind;
    throw Error("unknown boundary condition '" + text +
                "' (valid: slip_wall, symmetry, farfield, supersonic_inflow, supersonic_outflow)");
}

std::string name(BoundaryKind kind) {
    switch (kind) {
    case BoundaryKind::slip_wall:
        return "slip_wall";
    case BoundaryKind::symmetry:
        return "symmetry";
    case BoundaryKind::farfield:
        return "farfield";
    case BoundaryKind::supersonic_inflow:
        return "supersonic_inflow";
    case BoundaryKind::supersonic_outflow:
        return "supersonic_outflow";
    }
    return "?";
}

Primitive ghost_state(BoundaryKind kind, const Primitive& interior, const Primitive& freestream,
                      const Vec3& n, double grid_speed, const GasModel& gas) {
    switch (kind) {
    case BoundaryKind::slip_wall:
        return slip_wall_ghost(interior, n, grid_speed);
    case BoundaryKind::symmetry:
        return symmetry_ghost(interior, n);
    case BoundaryKind::farfield:
        return farfield_ghost(interior, freestream, n, grid_speed, gas);
    case BoundaryKind::supersonic_inflow:
        return supersonic_inflow_ghost(freestream);
    case BoundaryKind::supersonic_outflow:
        return supersonic_outflow_ghost(interior);
    }
    return interior;
}

FlowVector boundary_flux(BoundaryKind kind, const Primitive& face_state,
                         const Primitive& freestream, const Vec3& n, double grid_speed,
                         NumericalFlux flux, const GasModel& gas) {
    if (kind == BoundaryKind::slip_wall) return slip_wall_flux(face_state, n, grid_speed);
    if (kind == BoundaryKind::symmetry) return symmetry_flux(face_state, n);
    return flux(face_state, ghost_state(kind, face_state, freestream, n, grid_speed, gas), n,
                grid_speed, gas);
}

} // namespace spinflex
