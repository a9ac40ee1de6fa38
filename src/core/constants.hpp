// Physical constants, units and sign conventions of spinflex, written once.
// SI units throughout (m, kg, s, K, Pa, N); angles in radians inside the code.
//
// Body frame (structure and missile case): x along the axis from nose to base,
// z up (the "longitudinal" bending direction of the paper), y to the side (the
// "lateral" direction). Angular velocity omega is given in the body frame, rad/s.
// Flow frame: at zero angle of attack and sideslip the free stream flows along +x (the
// angle of attack turns it toward +z, the sideslip toward +y); the meshes' x axis is thus
// streamwise, which the cells' locality order uses (partition/distributed_mesh.cpp), as
// the streamwise block ILU does for a fluid at rest (src/flow/flow_solver.cpp).
#pragma once

namespace spinflex::constants {

inline constexpr double pi = 3.14159265358979323846;
inline constexpr double gas_constant_air_J_per_kgK = 287.053; // specific gas constant of air
inline constexpr double heat_capacity_ratio_air = 1.4;        // gamma of air, dimensionless
inline constexpr double metre_per_inch = 0.0254;
inline constexpr double newton_per_pound_force = 4.4482216152605;

} // namespace spinflex::constants
