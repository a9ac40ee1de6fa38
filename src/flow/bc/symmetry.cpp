// Symmetry plane: a slip wall that does not move normal to itself (mesh motion slides
// its nodes in the plane).
#include "flow/bc/boundary_condition.hpp"

namespace spinflex {

Primitive symmetry_ghost(const Primitive& interior, const Vec3& n) {
    return slip_wall_ghost(interior, n, 0.0);
}

FlowVector symmetry_flux(const Primitive& interior, const Vec3& n) {
    return slip_wall_flux(interior, n, 0.0);
}

} // namespace spinflex
