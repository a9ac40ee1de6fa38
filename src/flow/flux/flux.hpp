// Numerical fluxes of the ALE Euler equations, one file each, registered by name:
// "roe" (with Harten's entropy fix), "ausm_plus" (Liou 1996), "rusanov". Every flux is
// per unit face area through a face of unit normal n moving with normal grid speed
// grid_speed = v_grid . n: the convective terms use the relative normal velocity
// u . n - grid_speed, the energy flux carries p grid_speed (+ p (u.n - ...) as usual).
#pragma once

#include "flow/gas.hpp"

#include <string>

namespace spinflex {

using NumericalFlux = FlowVector (*)(const Primitive& left, const Primitive& right,
                                     const Vec3& normal, double grid_speed, const GasModel& gas);

FlowVector roe_flux(const Primitive& left, const Primitive& right, const Vec3& normal,
                    double grid_speed, const GasModel& gas);
FlowVector ausm_plus_flux(const Primitive& left, const Primitive& right, const Vec3& normal,
                          double grid_speed, const GasModel& gas);
FlowVector rusanov_flux(const Primitive& left, const Primitive& right, const Vec3& normal,
                        double grid_speed, const GasModel& gas);

// The exact ALE flux of one state: [rho V_r, rho u V_r + p n, rho E V_r + p u.n], V_r = u.n -
// grid_speed.
FlowVector physical_flux(const Primitive& state, const Vec3& normal, double grid_speed,
                         const GasModel& gas);

// The product (dF/dU) dU of that flux's Jacobian with a change dU of the conservative
// state u (whose primitive form is q): the linearisation the LU-SGS sweeps and the
// Newton-Krylov preconditioner use.
FlowVector physical_flux_jacobian_product(const Primitive& q, const double* u, const double* du,
                                          const Vec3& normal, double grid_speed,
                                          const GasModel& gas);

// d F / d q_k (k: rho, u, v, w, p), 5 columns of 5: of the exact flux of one state, and of
// Roe's flux on either side with the dissipation's matrix |A| of the Roe average held
// fixed (its change with the states is left out: exact where the two states agree).
void physical_flux_primitive_derivatives(const Primitive& q, const Vec3& normal, double grid_speed,
                                         const GasModel& gas, FlowVector* columns);
void roe_flux_primitive_derivatives(const Primitive& left, const Primitive& right,
                                    const Vec3& normal, double grid_speed, const GasModel& gas,
                                    FlowVector* left_columns, FlowVector* right_columns);

// By name ("roe", "ausm_plus", "rusanov"); throws with the list of valid names.
NumericalFlux numerical_flux(const std::string& name);

} // namespace spinflex
