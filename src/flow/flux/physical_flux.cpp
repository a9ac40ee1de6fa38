#include "core/error.hpp"
#include "flow/flux/flux.hpp"

namespace spinflex {

FlowVector physical_flux(const Primitive& q, const Vec3& n, double grid_speed,
                         const GasModel& gas) {
    const double normal_velocity = dot(q.velocity, n);
    const double relative = normal_velocity - grid_speed;
    const double mass = q.density * relative;
    const double energy =
        q.pressure / (gas.gamma - 1.0) + 0.5 * q.density * dot(q.velocity, q.velocity);
    return {mass, mass * q.velocity.x + q.pressure * n.x, mass * q.velocity.y + q.pressure * n.y,
            mass * q.velocity.z + q.pressure * n.z,
            energy * relative + q.pressure * normal_velocity};
}

NumericalFlux numerical_flux(const std::string& name) {
    if (name == "roe") return roe_flux;
    if (name == "ausm_plus") return ausm_plus_flux;
    if (name == "rusanov") return rusanov_flux;
    throw Error("unknown flux '" + name + "' (valid: roe, ausm_plus, rusanov)");
}

} // namespace spinflex
