// The flow sections of a case file, read strictly (unknown keys and impossible values
// are errors naming the key and the line):
//   gas:        {gamma, gas_constant}                                  (optional)
//   freestream: {mach, pressure, temperature, angle_of_attack_deg, sideslip_deg}
//   flutter:    {mach, speed_index, mass_ratio, wing_mass, root_chord, tip_chord, semispan,
//                torsion_frequency, angle_of_attack_deg}      (instead of freestream)
//   numerics:   {flux, order, limiter, venkatakrishnan_k, freeze_limiter_after_orders,
//                lusgs_relaxation, first_order_iterations,
//                limiter_subiterations, pseudo_time_solver: lu_sgs | newton_krylov,
//                krylov_iterations, krylov_tolerance, krylov_operator: matrix_free | first_order,
//                preconditioner: scalar | block_sgs | block_ilu, preconditioner_sweeps,
//                preconditioner_refresh: newton_step | physical_step,
//                preconditioner_refresh_steps, preconditioner_refresh_iterations (steady),
//                ilu_ordering: partition | streamwise,
//                preconditioner_flux_jacobian: finite_difference | frozen_dissipation,
//                preconditioner_states: cells | faces,
//                subiteration_start: previous_step | extrapolated, max_mach}
//   boundaries: {MARKER: slip_wall | symmetry | farfield | supersonic_inflow | supersonic_outflow}
//   time:       {mode: steady | unsteady, cfl, cfl_start, cfl_ramp_iterations,
//                cfl_adaptation: none | residual, cfl_min, cfl_max, cfl_growth, cfl_cut,
//                cfl_stall_iterations,
//                max_iterations, residual_drop_orders,                      (steady)
//                time_step, steps, max_subiterations, subiteration_drop_orders,
//                max_unconverged_steps, unconverged_below_orders,           (unsteady)
//                start: {steps, pseudo_time_solver, cfl, max_subiterations,
//                        subiteration_drop_orders, subiteration_start}}
//   motion:     {type: none | spin, spin_rate, centre_of_mass}               (prescribed)
//   forces:     {marker, reference_point, reference_area, reference_length}
// Angles are given in degrees in the file and converted to radians here.
#pragma once

#include "core/yaml_config.hpp"
#include "flow/cfl_control.hpp"
#include "flow/flow_solver.hpp"
#include "flow/flutter_freestream.hpp"

#include <string>

namespace spinflex {

// Unsteady: the sub-iterations of the first steps when they differ from the rest's
// (time.start): an impulsive start (the paper's missile: the steady flow on the mesh
// bent to eta_1 = 1) that stalls Newton-Krylov on the medium mesh is taken by LU-SGS,
// the steps after it by Newton-Krylov, more accurate per unit of work once past it. Its
// steps end on their residual drop alone: a stop on Q (aeroelastic.force_tolerance) is
// for the steps after it.
struct StartSubiterations {
    int steps = 0; // the steps 1 .. steps use these settings (0: no start phase)
    PseudoTimeSolver pseudo_time_solver = PseudoTimeSolver::lu_sgs;
    double cfl = 10.0;
    int max_subiterations = 20;
    double subiteration_drop_orders = 3.0; // (default: the run's)
    bool extrapolate_start = false;        // subiteration_start (default: the run's)
};

struct TimeSettings {
    bool unsteady = false;
    double cfl = 10.0;      // unsteady sub-iterations: the CFL; steady: the ramp's end or bound
    CflSettings steady_cfl; // steady: the ramp (to cfl), then optionally adaptive
    int max_iterations = 2000;
    double residual_drop_orders = 6.0;
    double time_step_s = 0.0;
    int steps = 0;
    int max_subiterations = 20;
    double subiteration_drop_orders = 3.0;
    // A run whose steps fall less than unconverged_below_orders in this many consecutive
    // steps is stopped with an error (0: never), keeping the last checkpoint written before
    // them: the coupled missile without spin lost its sub-iteration convergence at step
    // 2899 and, still running, diverged within 17 steps to a mesh turned inside out.
    int max_unconverged_steps = 5;
    double unconverged_below_orders = 1.0;
    StartSubiterations start;
};

// The case's one rigid motion: it moves the mesh and gives omega(t) to the structure.
struct MotionSettingsConfig {
    std::string type = "none";
    double spin_rate_rad_per_s = 0.0;
    Vec3 centre_of_mass_m;
    bool has_centre_of_mass = false; // given in the file (else the structure's, or 0)
    std::string source;              // "file:line" of the section, for messages
};

struct ForceSettings {
    std::string marker = "wall";
    Vec3 reference_point_m;
    double reference_area_m2 = 1.0, reference_length_m = 1.0;
};

struct FlowCase {
    FlowSettings flow;
    TimeSettings time;
    MotionSettingsConfig motion;
    ForceSettings forces;
    double mach = 0.0, temperature_K = 0.0;
    bool has_forces = false;         // a forces section was given
    bool from_flutter_point = false; // the free stream came from a flutter section
    FlutterPoint flutter_point;
    FlutterFreestream flutter_freestream;
    double angle_of_attack_rad = 0.0, sideslip_rad = 0.0;
};

bool has_flow_sections(const ConfigSection& root);
FlowCase read_flow_case(const ConfigSection& root);
// A flutter case at another speed index (the same Mach number and mass ratio): the free
// stream follows (flutter_freestream.hpp). Throws Error when the case has no flutter section.
void set_speed_index(FlowCase& flow_case, double speed_index);

} // namespace spinflex
