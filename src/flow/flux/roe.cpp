// Roe's approximate Riemann solver (Roe 1981) in ALE form, with Harten's entropy fix on
// all waves: |lambda| is replaced by (lambda^2 + delta^2) / (2 delta) when below
// delta = entropy_fix * (|V_r| + c) of the Roe-averaged state. The wave speeds are
// relative to the moving face; the eigenvectors are those of the absolute state, which
// makes the flux Galilean invariant with the grid.
#include "flow/flux/flux.hpp"

#include <algorithm>
#include <cmath>

namespace spinflex {
namespace {

constexpr double entropy_fix = 0.1;

double fixed_speed(double lambda, double delta) {
    const double magnitude = std::abs(lambda);
    return magnitude >= delta ? magnitude : (lambda * lambda + delta * delta) / (2.0 * delta);
}

} // namespace

FlowVector roe_flux(const Primitive& L, const Primitive& R, const Vec3& n, double grid_speed,
                    const GasModel& gas) {
    const FlowVector fl = physical_flux(L, n, grid_speed, gas);
    const FlowVector fr = physical_flux(R, n, grid_speed, gas);
    const double sl = std::sqrt(L.density), sr = std::sqrt(R.density);
    const double wl = sl / (sl + sr), wr = sr / (sl + sr);
    const double rho = sl * sr;
    const Vec3 u = L.velocity * wl + R.velocity * wr;
    const double H = total_enthalpy(L, gas) * wl + total_enthalpy(R, gas) * wr;
    const double q2 = dot(u, u);
    const double c = std::sqrt(std::max((gas.gamma - 1.0) * (H - 0.5 * q2), 1e-300));
    const double V = dot(u, n);
    const double Vr = V - grid_speed;
    const double dp = R.pressure - L.pressure, drho = R.density - L.density;
    const Vec3 du = R.velocity - L.velocity;
    const double dV = dot(du, n);
    const double delta = entropy_fix * (std::abs(Vr) + c);
    const double l1 = fixed_speed(Vr - c, delta), l234 = fixed_speed(Vr, delta),
                 l5 = fixed_speed(Vr + c, delta);

    const double a1 = l1 * (dp - rho * c * dV) / (2.0 * c * c);
    const double a5 = l5 * (dp + rho * c * dV) / (2.0 * c * c);
    const double a2 = l234 * (drho - dp / (c * c));
    const double a3 = l234 * rho;
    const Vec3 tangential = du - n * dV;
    FlowVector dissipation;
    dissipation[0] = a1 + a2 + a5;
    const Vec3 momentum = (u - n * c) * a1 + u * a2 + tangential * a3 + (u + n * c) * a5;
    dissipation[1] = momentum.x, dissipation[2] = momentum.y, dissipation[3] = momentum.z;
    dissipation[4] =
        a1 * (H - c * V) + a2 * 0.5 * q2 + a3 * (dot(u, du) - V * dV) + a5 * (H + c * V);
    FlowVector flux;
    for (int k = 0; k < flow_variables; ++k)
        flux[k] = 0.5 * (fl[k] + fr[k] - dissipation[k]);
    return flux;
}

} // namespace spinflex
