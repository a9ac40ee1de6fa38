// How a physical step of the dual-time sub-iterations starts: the state it starts from
// (an extrapolation of the last time levels, cell by cell) and the limiter it keeps
// (relaxed from the previous step's toward the live limiter of U^n). Pure per-cell
// functions; FlowSolver applies them (flow_solver.cpp), the settings are FlowSettings'
// extrapolate_start, quadratic_extrapolation and limiter_step_relaxation.
#pragma once

#include "flow/gas.hpp"

#include <algorithm>

namespace spinflex {

// The start of one cell's sub-iterations from its conservative states at t_n, t_(n-1) and
// t_(n-2) (u_nm2 null: only two levels): 3 u_n - 3 u_nm1 + u_nm2 (quadratic, exact for a
// state quadratic in time); else 2 u_n - u_nm1 (linear) where the levels jump (the second
// difference of density or energy above both the first and 1e-4 of the value) or where the
// quadratic one would take the density or pressure below half of U^n's; else u_n itself
// where the linear one would. Writes 5 values to start and returns the order used (2, 1, 0).
int extrapolated_cell_state(const double* u_n, const double* u_nm1, const double* u_nm2,
                            const GasModel& gas, double* start);

// One limiter factor of a step: relaxation r of the way from the previous step's factor
// to the live one, never above the live one (a larger factor could reconstruct outside
// the bounds the live limiter keeps). r = 1 is the live factor, to the bit.
inline double relaxed_limiter_factor(double previous, double live, double relaxation) {
    return std::min(live, live - (1.0 - relaxation) * (live - previous));
}

} // namespace spinflex
