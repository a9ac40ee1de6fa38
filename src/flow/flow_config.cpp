#include "flow/flow_config.hpp"

#include "core/constants.hpp"

#include <algorithm>
#include <cmath>

namespace spinflex {

bool has_flow_sections(const ConfigSection& root) {
    return root.has("freestream") || root.has("flutter") || root.has("time");
}

namespace {

Vec3 vector_of(const ConfigSection& section, const std::string& key) {
    const std::vector<double> v = section.numbers(key);
    if (v.size() != 3) section.fail(key, "expected three numbers [x, y, z] in m");
    return {v[0], v[1], v[2]};
}

void positive(const ConfigSection& section, const std::string& key, double value,
              const char* unit) {
    if (!(value > 0.0) || !std::isfinite(value))
        section.fail(key, std::string("must be positive (") + unit + ")");
}

// The steady run's CFL: a ramp (cfl_start -> cfl over cfl_ramp_iterations), then, with
// cfl_adaptation: residual, adaptive in the Newton-Krylov iterations within [cfl_min,
// cfl_max] (cfl_control.hpp).
void read_steady_cfl(const ConfigSection& time, TimeSettings& t) {
    CflSettings& c = t.steady_cfl;
    c.ramp_end = t.cfl;
    c.start = time.number("cfl_start", std::min(1.0, t.cfl));
    positive(time, "cfl_start", c.start, "dimensionless");
    if (c.start > t.cfl) time.fail("cfl_start", "is above cfl (the ramp's end)");
    c.ramp_iterations = time.count("cfl_ramp_iterations", c.ramp_iterations, 0);
    const std::string adaptation = time.text("cfl_adaptation", "none");
    if (adaptation != "none" && adaptation != "residual")
        time.fail("cfl_adaptation", "must be none or residual");
    c.adaptive = adaptation == "residual";
    for (const char* key : {"cfl_min", "cfl_max", "cfl_growth", "cfl_cut", "cfl_stall_iterations"})
        if (!c.adaptive && time.has(key))
            time.fail(key, "is a setting of cfl_adaptation: residual");
    c.minimum = time.number("cfl_min", std::min(c.minimum, t.cfl));
    positive(time, "cfl_min", c.minimum, "dimensionless");
    c.maximum = time.number("cfl_max", std::max(c.maximum, t.cfl));
    positive(time, "cfl_max", c.maximum, "dimensionless");
    if (c.minimum > t.cfl) time.fail("cfl_min", "is above cfl (where the adaptation starts)");
    if (c.maximum < t.cfl) time.fail("cfl_max", "is below cfl (where the adaptation starts)");
    c.growth = time.number("cfl_growth", c.growth);
    if (!(c.growth >= 1.0 && c.growth <= 10.0))
        time.fail("cfl_growth", "must be in [1, 10] (the factor after a falling residual)");
    c.cut = time.number("cfl_cut", c.cut);
    if (!(c.cut > 0.0 && c.cut < 1.0))
        time.fail("cfl_cut", "must be in (0, 1) (the factor after a rising residual)");
    c.stall_iterations = time.count("cfl_stall_iterations", c.stall_iterations, 0);
}

// An angle in degrees in the file, in radians here; |angle| < 90 deg.
double angle(const ConfigSection& section, const std::string& key) {
    const double degrees = section.number(key, 0.0);
    if (!(std::abs(degrees) < 90.0)) section.fail(key, "must lie between -90 and 90 degrees");
    return degrees * constants::pi / 180.0;
}

// The free stream's state from the case's Mach number, temperature, angles and pressure.
void set_freestream(FlowCase& c, double pressure) {
    const GasModel& gas = c.flow.gas;
    const double density = pressure / (gas.gas_constant_J_per_kgK * c.temperature_K);
    const double speed = c.mach * std::sqrt(gas.gamma * pressure / density);
    const double a = c.angle_of_attack_rad, b = c.sideslip_rad;
    // Body axes: x from nose to base (the stream flows along +x), z up. A positive angle
    // of attack is a stream coming from below: velocity V (cos a cos b, -sin b, sin a cos b).
    c.flow.freestream = {density,
                         {speed * std::cos(a) * std::cos(b), -speed * std::sin(b),
                          speed * std::sin(a) * std::cos(b)},
                         pressure};
}

} // namespace

void set_speed_index(FlowCase& c, double speed_index) {
    if (!c.from_flutter_point) throw Error("the case has no flutter section (a speed index)");
    if (!(speed_index > 0.0)) throw Error("the speed index must be positive");
    c.flutter_point.speed_index = speed_index;
    c.flutter_freestream = flutter_freestream(c.flutter_point, c.flow.gas);
    c.temperature_K = c.flutter_freestream.temperature_K;
    set_freestream(c, c.flutter_freestream.pressure_Pa);
}

namespace {
// subiteration_start (numerics and time.start): true for extrapolated (or, in numerics,
// extrapolated_quadratic, which *quadratic then reports), false for previous_step; the
// default when the key is absent.
bool extrapolated_start(const ConfigSection& section, bool by_default, bool* quadratic = nullptr) {
    const std::string kind =
        section.text("subiteration_start", by_default ? "extrapolated" : "previous_step");
    const bool quadratic_allowed = quadratic != nullptr;
    if (kind == "extrapolated_quadratic" && quadratic_allowed) {
        *quadratic = true;
        return true;
    }
    if (kind != "previous_step" && kind != "extrapolated")
        section.fail("subiteration_start",
                     "unknown start '" + kind + "' (valid: previous_step, extrapolated" +
                         (quadratic_allowed ? ", extrapolated_quadratic)"
                                            : "; the extrapolation's order is numerics')"));
    return kind == "extrapolated";
}

// time.start: the first steps' sub-iterations; what it leaves out is the run's.
void read_start_subiterations(const ConfigSection& start, TimeSettings& t, bool run_extrapolates) {
    start.allow_only({"steps", "pseudo_time_solver", "cfl", "max_subiterations",
                      "subiteration_drop_orders", "subiteration_start"});
    StartSubiterations& s = t.start;
    s.steps = start.required_count("steps", 1);
    try {
        s.pseudo_time_solver =
            pseudo_time_solver_from_name(start.text("pseudo_time_solver", "lu_sgs"));
    } catch (const Error& error) {
        start.fail("pseudo_time_solver", error.what());
    }
    if (s.pseudo_time_solver == PseudoTimeSolver::lu_sgs_then_newton_krylov)
        start.fail("pseudo_time_solver", "lu_sgs_then_newton_krylov is for steady runs (use "
                                         "lu_sgs or newton_krylov)");
    s.cfl = start.number("cfl", t.cfl);
    positive(start, "cfl", s.cfl, "dimensionless");
    s.max_subiterations = start.count("max_subiterations", t.max_subiterations, 1);
    s.subiteration_drop_orders =
        start.number("subiteration_drop_orders", t.subiteration_drop_orders);
    positive(start, "subiteration_drop_orders", s.subiteration_drop_orders, "orders of magnitude");
    s.extrapolate_start = extrapolated_start(start, run_extrapolates);
}
} // namespace

FlowCase read_flow_case(const ConfigSection& root) {
    FlowCase result;
    FlowSettings& flow = result.flow;
    if (root.has("gas")) {
        const ConfigSection gas = root.section("gas");
        gas.allow_only({"gamma", "gas_constant"});
        flow.gas.gamma = gas.number("gamma", flow.gas.gamma);
        flow.gas.gas_constant_J_per_kgK =
            gas.number("gas_constant", flow.gas.gas_constant_J_per_kgK);
        if (!(flow.gas.gamma > 1.0)) gas.fail("gamma", "must exceed 1");
        positive(gas, "gas_constant", flow.gas.gas_constant_J_per_kgK, "J/(kg K)");
    }
    double pressure = 0.0, alpha = 0.0, beta = 0.0;
    if (root.has("flutter")) {
        if (root.has("freestream"))
            root.fail("flutter", "give the free stream either as 'freestream' or as 'flutter' "
                                 "(similarity parameters), not both");
        const ConfigSection flutter = root.section("flutter");
        flutter.allow_only({"mach", "speed_index", "mass_ratio", "wing_mass", "root_chord",
                            "tip_chord", "semispan", "torsion_frequency", "angle_of_attack_deg"});
        FlutterPoint& point = result.flutter_point;
        point.mach = flutter.number("mach");
        point.speed_index = flutter.number("speed_index");
        point.mass_ratio = flutter.number("mass_ratio");
        point.wing_mass_kg = flutter.number("wing_mass");
        point.root_chord_m = flutter.number("root_chord");
        point.tip_chord_m = flutter.number("tip_chord");
        point.semispan_m = flutter.number("semispan");
        point.torsion_frequency_rad_per_s = flutter.number("torsion_frequency");
        positive(flutter, "mach", point.mach, "dimensionless");
        positive(flutter, "speed_index", point.speed_index, "dimensionless");
        positive(flutter, "mass_ratio", point.mass_ratio, "dimensionless");
        positive(flutter, "wing_mass", point.wing_mass_kg, "kg");
        positive(flutter, "root_chord", point.root_chord_m, "m");
        positive(flutter, "tip_chord", point.tip_chord_m, "m");
        positive(flutter, "semispan", point.semispan_m, "m");
        positive(flutter, "torsion_frequency", point.torsion_frequency_rad_per_s, "rad/s");
        result.flutter_freestream = flutter_freestream(point, flow.gas);
        result.from_flutter_point = true;
        result.mach = point.mach;
        pressure = result.flutter_freestream.pressure_Pa;
        result.temperature_K = result.flutter_freestream.temperature_K;
        alpha = angle(flutter, "angle_of_attack_deg");
    } else {
        const ConfigSection free = root.section("freestream");
        free.allow_only({"mach", "pressure", "temperature", "angle_of_attack_deg", "sideslip_deg"});
        result.mach = free.number("mach");
        pressure = free.number("pressure");
        result.temperature_K = free.number("temperature");
        positive(free, "mach", result.mach, "dimensionless");
        positive(free, "pressure", pressure, "Pa");
        positive(free, "temperature", result.temperature_K, "K");
        alpha = angle(free, "angle_of_attack_deg");
        beta = angle(free, "sideslip_deg");
    }
    result.angle_of_attack_rad = alpha, result.sideslip_rad = beta;
    set_freestream(result, pressure);

    flow.max_mach = result.mach < 1.0 ? 10.0 : 0.0; // (see FlowSettings::max_mach)
    if (root.has("numerics")) {
        const ConfigSection numerics = root.section("numerics");
        numerics.allow_only({"flux",
                             "order",
                             "limiter",
                             "venkatakrishnan_k",
                             "freeze_limiter_after_orders",
                             "freeze_limiter_after_stall_iterations",
                             "lusgs_relaxation",
                             "first_order_iterations",
                             "pseudo_time_solver",
                             "krylov_iterations",
                             "krylov_tolerance",
                             "krylov_operator",
                             "bounded_cell_cfl_factor",
                             "bounded_cell_least_cfl",
                             "limiter_subiterations",
                             "preconditioner_sweeps",
                             "preconditioner",
                             "preconditioner_refresh",
                             "preconditioner_refresh_steps",
                             "preconditioner_refresh_iterations",
                             "ilu_ordering",
                             "preconditioner_flux_jacobian",
                             "preconditioner_states",
                             "max_mach",
                             "subiteration_start",
                             "limiter_refreeze_tolerance",
                             "limiter_refreeze_relaxation",
                             "limiter_refreeze_every_iteration",
                             "anderson_depth",
                             "limiter_step_relaxation"});
        flow.flux = numerics.text("flux", flow.flux);
        try {
            numerical_flux(flow.flux);
            flow.limiter = limiter_from_name(numerics.text("limiter", "venkatakrishnan"));
        } catch (const Error& error) {
            numerics.fail(numerics.has("flux") ? "flux" : "limiter", error.what());
        }
        flow.order = numerics.count("order", 2, 1, 2);
        // K: 5 for Venkatakrishnan's (K h)^3, 0.05 for Wang's K (range) (the usual values).
        flow.venkatakrishnan_k = numerics.number(
            "venkatakrishnan_k",
            flow.limiter == Limiter::venkatakrishnan_wang ? 0.05 : flow.venkatakrishnan_k);
        positive(numerics, "venkatakrishnan_k", flow.venkatakrishnan_k, "dimensionless");
        flow.freeze_limiter_after_orders = numerics.number("freeze_limiter_after_orders", 0.0);
        flow.freeze_limiter_after_stall_iterations =
            numerics.count("freeze_limiter_after_stall_iterations", 0, 1);
        if (numerics.has("freeze_limiter_after_stall_iterations") &&
            !(flow.freeze_limiter_after_orders > 0.0))
            numerics.fail("freeze_limiter_after_stall_iterations",
                          "brings the freeze forward: it needs freeze_limiter_after_orders");
        flow.limiter_refreeze_tolerance = numerics.number("limiter_refreeze_tolerance", 0.0);
        flow.limiter_refreeze_relaxation =
            numerics.number("limiter_refreeze_relaxation", flow.limiter_refreeze_relaxation);
        if (numerics.has("limiter_refreeze_tolerance") && !(flow.limiter_refreeze_tolerance > 0.0))
            numerics.fail("limiter_refreeze_tolerance", "must be positive");
        if (flow.limiter_refreeze_tolerance > 0.0 && !(flow.freeze_limiter_after_orders > 0.0))
            numerics.fail("limiter_refreeze_tolerance",
                          "refreezes a frozen limiter: it needs freeze_limiter_after_orders");
        if (numerics.has("limiter_refreeze_relaxation") && !(flow.limiter_refreeze_tolerance > 0.0))
            numerics.fail("limiter_refreeze_relaxation", "needs limiter_refreeze_tolerance");
        if (!(flow.limiter_refreeze_relaxation > 0.0 && flow.limiter_refreeze_relaxation <= 1.0))
            numerics.fail("limiter_refreeze_relaxation", "must be in (0, 1]");
        flow.limiter_refreeze_every_iteration =
            numerics.flag("limiter_refreeze_every_iteration", false);
        if (flow.limiter_refreeze_every_iteration && !(flow.limiter_refreeze_tolerance > 0.0))
            numerics.fail("limiter_refreeze_every_iteration", "needs limiter_refreeze_tolerance");
        flow.lusgs_relaxation = numerics.number("lusgs_relaxation", 1.0);
        flow.first_order_iterations = numerics.count("first_order_iterations", 0, 0);
        if (flow.lusgs_relaxation < 1.0) numerics.fail("lusgs_relaxation", "must be at least 1");
        try {
            flow.pseudo_time_solver =
                pseudo_time_solver_from_name(numerics.text("pseudo_time_solver", "lu_sgs"));
        } catch (const Error& error) {
            numerics.fail("pseudo_time_solver", error.what());
        }
        if (flow.pseudo_time_solver == PseudoTimeSolver::lu_sgs_then_newton_krylov &&
            (flow.order != 2 || !(flow.freeze_limiter_after_orders > 0.0)))
            numerics.fail("pseudo_time_solver",
                          "lu_sgs_then_newton_krylov switches when the limiter freezes: it needs "
                          "order 2 and freeze_limiter_after_orders (else use newton_krylov)");
        flow.limiter_subiterations =
            numerics.count("limiter_subiterations", flow.limiter_subiterations, 0);
        flow.extrapolate_start = extrapolated_start(numerics, false, &flow.quadratic_extrapolation);
        flow.limiter_step_relaxation =
            numerics.number("limiter_step_relaxation", flow.limiter_step_relaxation);
        if (!(flow.limiter_step_relaxation > 0.0 && flow.limiter_step_relaxation <= 1.0))
            numerics.fail("limiter_step_relaxation", "must be in (0, 1]");
        if (numerics.has("limiter_step_relaxation") &&
            (flow.order != 2 || flow.limiter == Limiter::none))
            numerics.fail("limiter_step_relaxation",
                          "relaxes the limiter between physical steps: it needs order 2 and a "
                          "limiter");
        flow.krylov_iterations =
            numerics.count("krylov_iterations", flow.krylov_iterations, 1, 1000);
        flow.preconditioner = numerics.text("preconditioner", flow.preconditioner);
        if (flow.preconditioner != "scalar" && flow.preconditioner != "block_sgs" &&
            flow.preconditioner != "block_ilu")
            numerics.fail("preconditioner", "unknown preconditioner '" + flow.preconditioner +
                                                "' (valid: scalar, block_sgs, block_ilu)");
        flow.preconditioner_sweeps =
            numerics.count("preconditioner_sweeps", flow.preconditioner_sweeps, 1, 1000);
        const std::string refresh = numerics.text("preconditioner_refresh", "newton_step");
        if (refresh != "newton_step" && refresh != "physical_step")
            numerics.fail("preconditioner_refresh",
                          "unknown refresh '" + refresh + "' (valid: newton_step, physical_step)");
        if (refresh == "physical_step" && flow.preconditioner == "scalar")
            numerics.fail("preconditioner_refresh",
                          "physical_step keeps a block Jacobian: it needs preconditioner "
                          "block_sgs or block_ilu");
        flow.preconditioner_per_physical_step = refresh == "physical_step";
        flow.preconditioner_refresh_steps =
            numerics.count("preconditioner_refresh_steps", 1, 1, 1000000);
        if (flow.preconditioner_refresh_steps > 1 && !flow.preconditioner_per_physical_step)
            numerics.fail("preconditioner_refresh_steps",
                          "keeps the preconditioner across physical steps: it needs "
                          "preconditioner_refresh: physical_step");
        flow.preconditioner_refresh_iterations =
            numerics.count("preconditioner_refresh_iterations", 1, 1, 1000000);
        if (flow.preconditioner_refresh_iterations > 1 && flow.preconditioner == "scalar")
            numerics.fail("preconditioner_refresh_iterations",
                          "keeps a block Jacobian: it needs preconditioner block_sgs or block_ilu");
        flow.max_mach = numerics.number("max_mach", flow.max_mach);
        if (!(flow.max_mach > result.mach) && flow.max_mach != 0.0)
            numerics.fail("max_mach", "must be above the free-stream Mach number (or 0: no bound)");
        flow.krylov_tolerance = numerics.number("krylov_tolerance", flow.krylov_tolerance);
        if (!(flow.krylov_tolerance > 0.0 && flow.krylov_tolerance < 1.0))
            numerics.fail("krylov_tolerance",
                          "must lie between 0 and 1 (a relative residual drop)");
        flow.bounded_cell_cfl_factor =
            numerics.number("bounded_cell_cfl_factor", flow.bounded_cell_cfl_factor);
        if (!(flow.bounded_cell_cfl_factor > 0.0 && flow.bounded_cell_cfl_factor <= 1.0))
            numerics.fail("bounded_cell_cfl_factor", "must lie in (0, 1] (1: no cut)");
        flow.bounded_cell_least_cfl =
            numerics.number("bounded_cell_least_cfl", flow.bounded_cell_least_cfl);
        positive(numerics, "bounded_cell_least_cfl", flow.bounded_cell_least_cfl, "dimensionless");
        const std::string krylov_operator = numerics.text("krylov_operator", "matrix_free");
        if (krylov_operator != "matrix_free" && krylov_operator != "first_order")
            numerics.fail("krylov_operator", "unknown operator '" + krylov_operator +
                                                 "' (valid: matrix_free, first_order)");
        flow.krylov_first_order_jacobian = krylov_operator == "first_order";
        const std::string ilu_ordering = numerics.text("ilu_ordering", "partition");
        if (ilu_ordering != "partition" && ilu_ordering != "streamwise")
            numerics.fail("ilu_ordering",
                          "unknown ordering '" + ilu_ordering + "' (valid: partition, streamwise)");
        flow.ilu_streamwise = ilu_ordering == "streamwise";
        if (flow.ilu_streamwise && flow.preconditioner != "block_ilu")
            numerics.fail("ilu_ordering", "orders the block ILU's elimination: it needs "
                                          "preconditioner block_ilu");
        const std::string flux_jacobian =
            numerics.text("preconditioner_flux_jacobian", "finite_difference");
        if (flux_jacobian != "finite_difference" && flux_jacobian != "frozen_dissipation")
            numerics.fail("preconditioner_flux_jacobian",
                          "unknown Jacobian '" + flux_jacobian +
                              "' (valid: finite_difference, frozen_dissipation)");
        flow.frozen_dissipation_jacobian = flux_jacobian == "frozen_dissipation";
        if (flow.frozen_dissipation_jacobian && flow.flux != "roe")
            numerics.fail("preconditioner_flux_jacobian",
                          "frozen_dissipation is the Roe flux's Jacobian: it needs flux roe");
        const std::string states = numerics.text("preconditioner_states", "cells");
        if (states != "cells" && states != "faces")
            numerics.fail("preconditioner_states",
                          "unknown states '" + states + "' (valid: cells, faces)");
        flow.preconditioner_face_states = states == "faces";
        if (flow.preconditioner_face_states && flow.preconditioner == "scalar")
            numerics.fail("preconditioner_states",
                          "faces sets the block preconditioner's flux Jacobians: it needs "
                          "preconditioner block_ilu or block_sgs");
        // A restart builds kept factors again from the state they were built at; at face
        // states they would also need that moment's limiter, which a checkpoint does not keep.
        if (flow.preconditioner_face_states && flow.preconditioner_refresh_iterations > 1)
            numerics.fail("preconditioner_refresh_iterations",
                          "keeps factors that a restart builds again from their cell states: "
                          "it needs preconditioner_states: cells");
        flow.anderson_depth = numerics.count("anderson_depth", 0, 0, 50);
        if (flow.anderson_depth > 0 && flow.pseudo_time_solver == PseudoTimeSolver::lu_sgs)
            numerics.fail("anderson_depth", "accelerates the Newton-Krylov iterations of the "
                                            "frozen phase: it needs pseudo_time_solver "
                                            "newton_krylov or lu_sgs_then_newton_krylov");
        if (flow.krylov_first_order_jacobian && flow.preconditioner == "scalar")
            numerics.fail("krylov_operator",
                          "first_order uses the block preconditioner's Jacobian: it needs "
                          "preconditioner block_ilu or block_sgs");
    }

    const ConfigSection boundaries = root.section("boundaries");
    for (const auto& entry : boundaries.node()) {
        const std::string marker = entry.first.as<std::string>();
        BoundaryKind kind;
        try {
            kind = boundary_kind_from_name(entry.second.as<std::string>());
        } catch (const Error& error) {
            boundaries.fail(marker, error.what());
        }
        if (kind == BoundaryKind::supersonic_inflow && result.mach <= 1.0)
            boundaries.fail(marker, "supersonic_inflow needs a free-stream Mach number above 1");
        flow.boundaries.emplace_back(marker, kind);
    }

    const ConfigSection time = root.section("time");
    time.allow_only({"mode", "cfl", "cfl_start", "cfl_ramp_iterations", "cfl_adaptation", "cfl_min",
                     "cfl_max", "cfl_growth", "cfl_cut", "cfl_stall_iterations", "max_iterations",
                     "residual_drop_orders", "time_step", "steps", "max_subiterations",
                     "subiteration_drop_orders", "max_unconverged_steps",
                     "unconverged_below_orders", "start"});
    TimeSettings& t = result.time;
    const std::string mode = time.text("mode");
    if (mode != "steady" && mode != "unsteady") time.fail("mode", "must be steady or unsteady");
    t.unsteady = mode == "unsteady";
    t.cfl = time.number("cfl", t.cfl);
    positive(time, "cfl", t.cfl, "dimensionless");
    read_steady_cfl(time, t);
    if (t.unsteady && time.has("cfl_adaptation"))
        time.fail("cfl_adaptation", "is for steady runs (the sub-iterations run at cfl)");
    if (t.unsteady && flow.limiter_refreeze_tolerance > 0.0)
        time.fail("mode", "numerics.limiter_refreeze_tolerance is for steady runs (the "
                          "sub-iterations keep their step's limiter: limiter_subiterations)");
    if (!t.unsteady && flow.limiter_step_relaxation < 1.0)
        time.fail("mode", "numerics.limiter_step_relaxation is for unsteady runs (it relaxes "
                          "the limiter from one physical step to the next)");
    if (t.unsteady && flow.anderson_depth > 0)
        time.fail("mode", "numerics.anderson_depth is for steady runs (it accelerates the "
                          "pseudo-time iterations to a steady state)");
    if (t.unsteady && flow.preconditioner_refresh_iterations > 1)
        time.fail("mode", "numerics.preconditioner_refresh_iterations is for steady runs (the "
                          "sub-iterations keep theirs with preconditioner_refresh: physical_step)");
    if (t.unsteady && flow.pseudo_time_solver == PseudoTimeSolver::lu_sgs_then_newton_krylov)
        time.fail("mode", "numerics.pseudo_time_solver lu_sgs_then_newton_krylov is for steady "
                          "runs (use lu_sgs or newton_krylov)");
    t.max_iterations = time.count("max_iterations", t.max_iterations, 1);
    t.residual_drop_orders = time.number("residual_drop_orders", t.residual_drop_orders);
    positive(time, "residual_drop_orders", t.residual_drop_orders, "orders of magnitude");
    if (t.unsteady) {
        t.time_step_s = time.number("time_step");
        positive(time, "time_step", t.time_step_s, "s");
        t.steps = time.required_count("steps", 1);
        t.max_subiterations = time.count("max_subiterations", t.max_subiterations, 1);
        t.subiteration_drop_orders =
            time.number("subiteration_drop_orders", t.subiteration_drop_orders);
        positive(time, "subiteration_drop_orders", t.subiteration_drop_orders,
                 "orders of magnitude");
        t.max_unconverged_steps = time.count("max_unconverged_steps", t.max_unconverged_steps, 0);
        t.unconverged_below_orders =
            time.number("unconverged_below_orders", t.unconverged_below_orders);
        positive(time, "unconverged_below_orders", t.unconverged_below_orders,
                 "orders of magnitude");
        if (time.has("start"))
            read_start_subiterations(time.section("start"), t, flow.extrapolate_start);
    } else if (time.has("start")) {
        time.fail("start", "is for unsteady runs (the sub-iterations of the first steps)");
    }

    if (root.has("motion")) {
        const ConfigSection motion = root.section("motion");
        motion.allow_only({"type", "spin_rate", "centre_of_mass"});
        result.motion.type = motion.text("type");
        if (result.motion.type != "none" && result.motion.type != "spin")
            motion.fail("type", "must be none or spin (prescribed motions)");
        result.motion.spin_rate_rad_per_s = motion.number("spin_rate", 0.0);
        result.motion.source = motion.location();
        if (motion.has("centre_of_mass")) {
            result.motion.centre_of_mass_m = vector_of(motion, "centre_of_mass");
            result.motion.has_centre_of_mass = true;
        }
        if (result.motion.type == "none" && result.motion.spin_rate_rad_per_s != 0.0)
            motion.fail("spin_rate", "given with type: none (use type: spin)");
        if (result.motion.type != "none" && !t.unsteady)
            motion.fail("type", "a moving mesh needs time.mode: unsteady");
    }
    if (root.has("forces")) {
        result.has_forces = true;
        const ConfigSection forces = root.section("forces");
        forces.allow_only({"marker", "reference_point", "reference_area", "reference_length"});
        result.forces.marker = forces.text("marker", "wall");
        if (forces.has("reference_point"))
            result.forces.reference_point_m = vector_of(forces, "reference_point");
        result.forces.reference_area_m2 = forces.number("reference_area", 1.0);
        result.forces.reference_length_m = forces.number("reference_length", 1.0);
        positive(forces, "reference_area", result.forces.reference_area_m2, "m^2");
        positive(forces, "reference_length", result.forces.reference_length_m, "m");
    }
    return result;
}

} // namespace spinflex
