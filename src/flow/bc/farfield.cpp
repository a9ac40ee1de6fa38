// Far field by characteristics (Riemann invariants of the velocity relative to the
// moving boundary). Supersonic: free stream in, interior out. Subsonic: the outgoing
// invariant R+ = V_r + 2c/(gamma-1) from the interior, the incoming R- from the free
// stream; entropy and tangential velocity from the upwind side.
#include "flow/bc/boundary_condition.hpp"

#include <cmath>

namespace spinflex {

Primitive farfield_ghost(const Primitive& interior, const Primitive& freestream, const Vec3& n,
                         double grid_speed, const GasModel& gas) {
    const double g = gas.gamma;
    const double ci = sound_speed(interior, gas), cf = sound_speed(freestream, gas);
    const double vi = dot(interior.velocity, n) - grid_speed;
    const double vf = dot(freestream.velocity, n) - grid_speed;
    if (std::abs(vi) >= ci) return vi < 0.0 ? freestream : interior;
    const double outgoing = vi + 2.0 * ci / (g - 1.0);
    const double incoming = vf - 2.0 * cf / (g - 1.0);
    const double vb = 0.5 * (outgoing + incoming);
    const double cb = 0.25 * (g - 1.0) * (outgoing - incoming);
    const Primitive& upwind = vb < 0.0 ? freestream : interior;
    const double entropy = upwind.pressure / std::pow(upwind.density, g);
    Primitive ghost;
    ghost.density = std::pow(cb * cb / (g * entropy), 1.0 / (g - 1.0));
    ghost.pressure = ghost.density * cb * cb / g;
    const double upwind_normal = dot(upwind.velocity, n);
    ghost.velocity = upwind.velocity + n * (vb + grid_speed - upwind_normal);
    return ghost;
}

} // namespace spinflex
