// AUSM+ (Liou, J. Comput. Phys. 129, 1996) in ALE form: Mach numbers of the velocity
// relative to the moving face, split with the fourth-order polynomials (alpha = 3/16,
// beta = 1/8), upwinded mass flux carrying (1, u, H), pressure flux p_1/2 (0, n, grid
// speed). The interface sound speed is the mean of the two sides' (a Galilean-invariant
// choice; Liou's critical-speed variant depends on the absolute total enthalpy).
#include "flow/flux/flux.hpp"

#include <cmath>

namespace spinflex {
namespace {

constexpr double alpha = 3.0 / 16.0, beta = 1.0 / 8.0;

double mach_plus(double M) {
    if (std::abs(M) >= 1.0) return 0.5 * (M + std::abs(M));
    const double s = M * M - 1.0;
    return 0.25 * (M + 1.0) * (M + 1.0) + beta * s * s;
}
double mach_minus(double M) {
    if (std::abs(M) >= 1.0) return 0.5 * (M - std::abs(M));
    const double s = M * M - 1.0;
    return -0.25 * (M - 1.0) * (M - 1.0) - beta * s * s;
}
double pressure_plus(double M) {
    if (std::abs(M) >= 1.0) return M > 0.0 ? 1.0 : 0.0;
    const double s = M * M - 1.0;
    return 0.25 * (M + 1.0) * (M + 1.0) * (2.0 - M) + alpha * M * s * s;
}
double pressure_minus(double M) {
    if (std::abs(M) >= 1.0) return M < 0.0 ? 1.0 : 0.0;
    const double s = M * M - 1.0;
    return 0.25 * (M - 1.0) * (M - 1.0) * (2.0 + M) - alpha * M * s * s;
}

} // namespace

FlowVector ausm_plus_flux(const Primitive& L, const Primitive& R, const Vec3& n, double grid_speed,
                          const GasModel& gas) {
    const double c = 0.5 * (sound_speed(L, gas) + sound_speed(R, gas));
    const double Ml = (dot(L.velocity, n) - grid_speed) / c;
    const double Mr = (dot(R.velocity, n) - grid_speed) / c;
    const double m = mach_plus(Ml) + mach_minus(Mr);
    const double p = pressure_plus(Ml) * L.pressure + pressure_minus(Mr) * R.pressure;
    const Primitive& upwind = m >= 0.0 ? L : R;
    const double mass = c * m * upwind.density;
    const double H = total_enthalpy(upwind, gas);
    return {mass, mass * upwind.velocity.x + p * n.x, mass * upwind.velocity.y + p * n.y,
            mass * upwind.velocity.z + p * n.z, mass * H + p * grid_speed};
}

} // namespace spinflex
