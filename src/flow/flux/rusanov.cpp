// Rusanov (local Lax-Friedrichs) flux: the mean of the two ALE fluxes minus the largest
// relative wave speed times the jump of the conservative state. Very dissipative and
// very robust: the fallback for difficult starts.
#include "flow/flux/flux.hpp"

#include <algorithm>
#include <cmath>

namespace spinflex {

FlowVector rusanov_flux(const Primitive& L, const Primitive& R, const Vec3& n, double grid_speed,
                        const GasModel& gas) {
    const FlowVector fl = physical_flux(L, n, grid_speed, gas),
                     fr = physical_flux(R, n, grid_speed, gas);
    const FlowVector ul = conservative(L, gas), ur = conservative(R, gas);
    const double speed = std::max(std::abs(dot(L.velocity, n) - grid_speed) + sound_speed(L, gas),
                                  std::abs(dot(R.velocity, n) - grid_speed) + sound_speed(R, gas));
    FlowVector flux;
    for (int k = 0; k < flow_variables; ++k)
        flux[k] = 0.5 * (fl[k] + fr[k]) - 0.5 * speed * (ur[k] - ul[k]);
    return flux;
}

} // namespace spinflex
