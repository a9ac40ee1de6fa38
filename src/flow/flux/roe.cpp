// Roe's approximate Riemann solver (Roe 1981) in ALE form, with Harten's entropy fix on
// all waves: |lambda| is replaced by (lambda^2 + delta^2) / (2 delta) when below
// delta = entropy_fix * (|V_r| + c) of the Roe-averaged state. The wave speeds are
// relative to the moving face; the eigenvectors are those of the absolute state, which
// makes the flux Galilean invariant with the grid. Also its derivatives with the Roe
// average's |A| held fixed (the block preconditioner's frozen_dissipation_jacobian).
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

// The Roe-averaged state of a face and its entropy-fixed wave speeds.
struct RoeAverage {
    double rho, H, q2, c, V, l1, l234, l5;
    Vec3 u;
};

RoeAverage roe_average(const Primitive& L, const Primitive& R, const Vec3& n, double grid_speed,
                       const GasModel& gas) {
    const double sl = std::sqrt(L.density), sr = std::sqrt(R.density);
    const double wl = sl / (sl + sr), wr = sr / (sl + sr);
    RoeAverage a;
    a.rho = sl * sr;
    a.u = L.velocity * wl + R.velocity * wr;
    a.H = total_enthalpy(L, gas) * wl + total_enthalpy(R, gas) * wr;
    a.q2 = dot(a.u, a.u);
    a.c = std::sqrt(std::max((gas.gamma - 1.0) * (a.H - 0.5 * a.q2), 1e-300));
    a.V = dot(a.u, n);
    const double Vr = a.V - grid_speed;
    const double delta = entropy_fix * (std::abs(Vr) + a.c);
    a.l1 = fixed_speed(Vr - a.c, delta), a.l234 = fixed_speed(Vr, delta),
    a.l5 = fixed_speed(Vr + a.c, delta);
    return a;
}

// |A| (U_R - U_L) at the averaged state, from the primitive differences.
FlowVector roe_dissipation(const RoeAverage& a, const Vec3& n, double drho, const Vec3& du,
                           double dp) {
    const double rho = a.rho, c = a.c, V = a.V, H = a.H, q2 = a.q2;
    const Vec3& u = a.u;
    const double dV = dot(du, n);
    const double a1 = a.l1 * (dp - rho * c * dV) / (2.0 * c * c);
    const double a5 = a.l5 * (dp + rho * c * dV) / (2.0 * c * c);
    const double a2 = a.l234 * (drho - dp / (c * c));
    const double a3 = a.l234 * rho;
    const Vec3 tangential = du - n * dV;
    FlowVector dissipation;
    dissipation[0] = a1 + a2 + a5;
    const Vec3 momentum = (u - n * c) * a1 + u * a2 + tangential * a3 + (u + n * c) * a5;
    dissipation[1] = momentum.x, dissipation[2] = momentum.y, dissipation[3] = momentum.z;
    dissipation[4] =
        a1 * (H - c * V) + a2 * 0.5 * q2 + a3 * (dot(u, du) - V * dV) + a5 * (H + c * V);
    return dissipation;
}

} // namespace

FlowVector roe_flux(const Primitive& L, const Primitive& R, const Vec3& n, double grid_speed,
                    const GasModel& gas) {
    const FlowVector fl = physical_flux(L, n, grid_speed, gas);
    const FlowVector fr = physical_flux(R, n, grid_speed, gas);
    const RoeAverage average = roe_average(L, R, n, grid_speed, gas);
    const FlowVector dissipation = roe_dissipation(
        average, n, R.density - L.density, R.velocity - L.velocity, R.pressure - L.pressure);
    FlowVector flux;
    for (int k = 0; k < flow_variables; ++k)
        flux[k] = 0.5 * (fl[k] + fr[k] - dissipation[k]);
    return flux;
}

// F = (f(L) + f(R) - D) / 2 with D = |A| (q_R - q_L) linear in the primitive differences
// once the average is held: d F / d q_L = (f'(L) + |A|) / 2, d F / d q_R = (f'(R) - |A|) / 2,
// the columns of |A| being D of unit differences.
void roe_flux_primitive_derivatives(const Primitive& L, const Primitive& R, const Vec3& n,
                                    double grid_speed, const GasModel& gas, FlowVector* left,
                                    FlowVector* right) {
    physical_flux_primitive_derivatives(L, n, grid_speed, gas, left);
    physical_flux_primitive_derivatives(R, n, grid_speed, gas, right);
    const RoeAverage average = roe_average(L, R, n, grid_speed, gas);
    for (int k = 0; k < flow_variables; ++k) {
        const Vec3 du{k == 1 ? 1.0 : 0.0, k == 2 ? 1.0 : 0.0, k == 3 ? 1.0 : 0.0};
        const FlowVector column =
            roe_dissipation(average, n, k == 0 ? 1.0 : 0.0, du, k == 4 ? 1.0 : 0.0);
        for (int r = 0; r < flow_variables; ++r) {
            left[k][r] = 0.5 * (left[k][r] + column[r]);
            right[k][r] = 0.5 * (right[k][r] - column[r]);
        }
    }
}

} // namespace spinflex
