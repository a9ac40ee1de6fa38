// Ideal gas and the flow state of the Euler equations: primitive variables (rho, u, v,
// w, p) and conservative ones (rho, rho u, rho v, rho w, rho E), SI units.
#pragma once

#include "core/constants.hpp"
#include "core/vec3.hpp"

#include <array>
#include <cmath>

namespace spinflex {

inline constexpr int flow_variables = 5;
using FlowVector = std::array<double, flow_variables>;

struct GasModel {
    double gamma = constants::heat_capacity_ratio_air;
    double gas_constant_J_per_kgK = constants::gas_constant_air_J_per_kgK;
};

struct Primitive {
    double density = 0.0;  // kg/m^3
    Vec3 velocity;         // m/s
    double pressure = 0.0; // Pa
};

inline double sound_speed(const Primitive& q, const GasModel& gas) {
    return std::sqrt(gas.gamma * q.pressure / q.density);
}
inline double total_enthalpy(const Primitive& q, const GasModel& gas) {
    return gas.gamma / (gas.gamma - 1.0) * q.pressure / q.density +
           0.5 * dot(q.velocity, q.velocity);
}
inline FlowVector conservative(const Primitive& q, const GasModel& gas) {
    const double kinetic = 0.5 * q.density * dot(q.velocity, q.velocity);
    return {q.density, q.density * q.velocity.x, q.density * q.velocity.y, q.density * q.velocity.z,
            q.pressure / (gas.gamma - 1.0) + kinetic};
}
inline Primitive primitive(const double* u, const GasModel& gas) {
    Primitive q;
    q.density = u[0];
    const double inverse = 1.0 / u[0];
    q.velocity = {u[1] * inverse, u[2] * inverse, u[3] * inverse};
    q.pressure = (gas.gamma - 1.0) * (u[4] - 0.5 * u[0] * dot(q.velocity, q.velocity));
    return q;
}
inline Primitive primitive(const FlowVector& u, const GasModel& gas) {
    return primitive(u.data(), gas);
}
// Scales of the conservative unknowns for norms that weigh them alike: the free-stream
// density, momentum rho (|V| + c) and energy rho (|V| + c)^2 (kg/m^3, kg/(m^2 s), J/m^3).
inline FlowVector conservative_scales(const Primitive& freestream, const GasModel& gas) {
    const double rho = freestream.density;
    const double q = norm(freestream.velocity) + sound_speed(freestream, gas);
    return {rho, rho * q, rho * q, rho * q, rho * q * q};
}
// A primitive state stored as five numbers (rho, u, v, w, p), as the solver keeps them.
inline Primitive to_primitive(const double* p) {
    return {p[0], {p[1], p[2], p[3]}, p[4]};
}

} // namespace spinflex
