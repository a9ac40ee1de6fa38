// Moving slip wall: no flow through the wall, which moves with normal speed grid_speed.
// Flux: mass 0, momentum p n, energy p grid_speed (the work of the moving wall). Ghost:
// the interior state with its relative normal velocity reflected.
#include "flow/bc/boundary_condition.hpp"

namespace spinflex {

Primitive slip_wall_ghost(const Primitive& interior, const Vec3& n, double grid_speed) {
    Primitive ghost = interior;
    const double relative = dot(interior.velocity, n) - grid_speed;
    ghost.velocity = interior.velocity - n * (2.0 * relative);
    return ghost;
}

FlowVector slip_wall_flux(const Primitive& interior, const Vec3& n, double grid_speed) {
    const double p = interior.pressure;
    return {0.0, p * n.x, p * n.y, p * n.z, p * grid_speed};
}

} // namespace spinflex
