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

void physical_flux_primitive_derivatives(const Primitive& q, const Vec3& n, double grid_speed,
                                         const GasModel& gas, FlowVector* columns) {
    const Vec3& v = q.velocity;
    const double normal_velocity = dot(v, n), relative = normal_velocity - grid_speed;
    const double speed_squared = dot(v, v);
    const double energy = q.pressure / (gas.gamma - 1.0) + 0.5 * q.density * speed_squared;
    const double u[3] = {v.x, v.y, v.z}, normal[3] = {n.x, n.y, n.z};
    columns[0] = {relative, v.x * relative, v.y * relative, v.z * relative,
                  0.5 * speed_squared * relative};
    for (int i = 0; i < 3; ++i) {
        FlowVector& column = columns[1 + i];
        column[0] = q.density * normal[i];
        for (int r = 0; r < 3; ++r)
            column[1 + r] = q.density * ((r == i ? relative : 0.0) + u[r] * normal[i]);
        column[4] = q.density * u[i] * relative + (energy + q.pressure) * normal[i];
    }
    columns[4] = {0.0, n.x, n.y, n.z, relative / (gas.gamma - 1.0) + normal_velocity};
}

FlowVector physical_flux_jacobian_product(const Primitive& q, const double* u, const double* du,
                                          const Vec3& n, double grid_speed, const GasModel& gas) {
    const Vec3& v = q.velocity;
    const Vec3 dm{du[1], du[2], du[3]};
    const double inverse_density = 1.0 / u[0];
    const Vec3 dv = (dm - v * du[0]) * inverse_density;
    const double dp = (gas.gamma - 1.0) * (du[4] - dot(v, dm) + 0.5 * dot(v, v) * du[0]);
    const double normal_velocity = dot(v, n), relative = normal_velocity - grid_speed;
    const double d_normal_velocity = dot(dv, n);
    return {dot(dm, n) - grid_speed * du[0], dm.x * relative + u[1] * d_normal_velocity + dp * n.x,
            dm.y * relative + u[2] * d_normal_velocity + dp * n.y,
            dm.z * relative + u[3] * d_normal_velocity + dp * n.z,
            du[4] * relative + (u[4] + q.pressure) * d_normal_velocity + dp * normal_velocity};
}

NumericalFlux numerical_flux(const std::string& name) {
    if (name == "roe") return roe_flux;
    if (name == "ausm_plus") return ausm_plus_flux;
    if (name == "rusanov") return rusanov_flux;
    throw Error("unknown flux '" + name + "' (valid: roe, ausm_plus, rusanov)");
}

} // namespace spinflex
