#include "app/flow_run.hpp"

#include "core/collective_error.hpp"
#include "flow/flow_config.hpp"
#include "io/checkpoint.hpp"
#include "io/field_writer.hpp"
#include "io/hdf5_file.hpp"
#include "io/time_history.hpp"
#include "motion/mesh_motion.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

namespace spinflex::app {
namespace {

using Clock = std::chrono::steady_clock;

struct Coefficients {
    double cx, cy, cz, cmx, cmy, cmz;
};

Coefficients coefficients(const FlowSolver& solver, const ForceSettings& forces) {
    const ForceReport f = solver.forces(forces.marker, forces.reference_point_m);
    const double qs = solver.dynamic_pressure() * forces.reference_area_m2;
    const double qsl = qs * forces.reference_length_m;
    return {f.force_N.x / qs,    f.force_N.y / qs,    f.force_N.z / qs,
            f.moment_Nm.x / qsl, f.moment_Nm.y / qsl, f.moment_Nm.z / qsl};
}

void write_fields(const Communicator& world, const DistributedMesh& mesh, const FlowSolver& solver,
                  const std::string& path, double time) {
    const Mesh& m = mesh.mesh;
    std::vector<double> density(m.cell_count()), velocity(std::size_t(m.cell_count()) * 3),
        pressure(m.cell_count()), mach(m.cell_count());
    for (Index c = 0; c < m.cell_count(); ++c) {
        const Primitive q = primitive(&solver.state()[std::size_t(c) * 5], solver.settings().gas);
        density[c] = q.density, pressure[c] = q.pressure;
        velocity[3 * c] = q.velocity.x, velocity[3 * c + 1] = q.velocity.y,
                     velocity[3 * c + 2] = q.velocity.z;
        mach[c] = norm(q.velocity) / sound_speed(q, solver.settings().gas);
    }
    const std::vector<double> cp = solver.pressure_coefficients();
    write_solution(world, mesh, path,
                   {{"density", density, 1},
                    {"velocity", velocity, 3},
                    {"pressure", pressure, 1},
                    {"mach", mach, 1}},
                   {{"pressure_coefficient", cp, 1}}, time);
}

// A steady checkpoint: the state, and the limiter (frozen or not) for an exact restart.
std::vector<CellField> checkpoint_fields(FlowSolver& solver) {
    std::vector<CellField> fields{{"state", solver.state(), 5}};
    if (!solver.limiter_factors().empty())
        fields.push_back({"limiter", solver.limiter_factors(), 5});
    return fields;
}

} // namespace

int run_flow(const Communicator& world, DistributedMesh& mesh, const ConfigSection& root,
             const FlowRunPaths& paths) {
    FlowCase flow_case;
    try {
        flow_case = read_flow_case(root);
    } catch (const Error& error) {
        throw CollectiveError(error.what());
    }
    const TimeSettings& time = flow_case.time;
    FlowSolver solver(world, mesh, flow_case.flow);
    const auto start = Clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
    auto log = [&](const char* format, auto... values) {
        if (!world.is_root()) return;
        std::printf(format, values...);
        std::fflush(stdout);
    };
    std::filesystem::create_directories(paths.output_directory);
    const std::filesystem::path folder(paths.output_directory);
    const std::string checkpoint_path = (folder / (paths.name + "_checkpoint.h5")).string();
    const std::string solution_path = (folder / (paths.name + ".h5")).string();

    long long first_iteration = 0;
    double physical_time = 0.0;
    // An unsteady checkpoint: U^(n-1), restored once the mesh motion exists.
    std::vector<double> restart_previous_state;
    if (!paths.restart_file.empty()) {
        CheckpointInfo info;
        auto fields = read_checkpoint(world, mesh, paths.restart_file,
                                      {"state", "state_n?", "limiter?"}, info);
        solver.state() = fields.at("state");
        solver.set_iteration_count(info.solver_iterations);
        const bool steady_checkpoint = info.time == 0.0;
        if (!time.unsteady && !steady_checkpoint)
            throw CollectiveError(paths.restart_file +
                                  ": a checkpoint of an unsteady run cannot start a steady one");
        if (time.unsteady && !steady_checkpoint) {
            const double dt = info.time / double(info.step);
            if (std::abs(dt - time.time_step_s) > 1e-9 * time.time_step_s) {
                char message[160];
                std::snprintf(message, sizeof message,
                              ": written with time step %.6g s, but this case has %.6g s (BDF2 "
                              "needs one constant step)",
                              dt, time.time_step_s);
                throw CollectiveError(paths.restart_file + message);
            }
            if (!fields.count("state_n"))
                throw CollectiveError(paths.restart_file +
                                      ": no state_n field (previous time level)");
            restart_previous_state = std::move(fields.at("state_n"));
        }
        if (!time.unsteady && fields.count("limiter"))
            solver.set_limiter(std::move(fields.at("limiter")), info.limiter_frozen);
        // An unsteady run from a steady solution begins at step 0; otherwise continue.
        first_iteration = time.unsteady && steady_checkpoint ? 0 : info.step;
        physical_time = time.unsteady && steady_checkpoint ? 0.0 : info.time;
        if (info.residual_reference > 0.0 && !time.unsteady)
            solver.set_residual_reference(info.residual_reference);
        log("[%8.2f s] restarted from %s at iteration/step %lld, t = %.6g s\n", elapsed(),
            paths.restart_file.c_str(), first_iteration, physical_time);
    }
    auto report_fallbacks = [&] {
        if (solver.krylov_fallbacks() > 0)
            log("[%8.2f s] note: %lld Newton-Krylov iterations gave a non-finite step and fell "
                "back to LU-SGS (lower the CFL number if this is frequent)\n",
                elapsed(), solver.krylov_fallbacks());
    };
    auto checkpoint_info = [&](long long step, double t) {
        return CheckpointInfo{step, t, solver.residual_reference(), solver.iteration_count(),
                              solver.limiter_frozen()};
    };

    std::unique_ptr<Hdf5File> history_file;
    std::unique_ptr<TimeHistory> history;
    if (world.is_root()) {
        const std::string history_path = (folder / (paths.name + "_history.h5")).string();
        // A run that continues another (restart at iteration or step > 0) continues its
        // history; a new run, also one started from another run's flow, starts a new one.
        const bool continues = first_iteration > 0 && std::filesystem::exists(history_path);
        history_file = std::make_unique<Hdf5File>(history_path, continues ? Hdf5Mode::read_write
                                                                          : Hdf5Mode::create);
        history = std::make_unique<TimeHistory>(
            *history_file, "/history",
            std::vector<std::string>{"iteration", "time", "residual", "relative", "subiterations",
                                     "residual_evaluations", "cx", "cy", "cz", "cmx", "cmy",
                                     "cmz"});
        if (continues) history->keep_rows_before(double(first_iteration));
    }
    auto record = [&](long long iteration, double t, const ResidualReport& residual,
                      int subiterations, int evaluations) {
        const Coefficients c = coefficients(solver, flow_case.forces);
        if (history)
            history->append(std::vector<double>{
                double(iteration), t, residual.density_rms, residual.relative,
                double(subiterations), double(evaluations), c.cx, c.cy, c.cz, c.cmx, c.cmy, c.cmz});
        return c;
    };
    std::vector<double> last_good = solver.state();
    auto on_divergence = [&](const FlowDivergence& error, long long iteration) {
        solver.state() = last_good;
        write_checkpoint(world, mesh, checkpoint_path, checkpoint_fields(solver),
                         checkpoint_info(iteration, 0.0));
        write_fields(world, mesh, solver, solution_path, physical_time);
        throw CollectiveError(std::string(error.what()) + "; the last good state is in " +
                              checkpoint_path);
    };

    if (!time.unsteady) {
        log("[%8.2f s] steady run: %s flux, order %d, CFL %.3g -> %.3g over %d iterations, target "
            "%.1f orders\n",
            elapsed(), flow_case.flow.flux.c_str(), flow_case.flow.order, time.cfl_start, time.cfl,
            time.cfl_ramp_iterations, time.residual_drop_orders);
        const double target = std::pow(10.0, -time.residual_drop_orders);
        ResidualReport residual;
        long long iteration = first_iteration, completed = first_iteration;
        long long last_logged = first_iteration - 1;
        auto last = Clock::now();
        for (; iteration < first_iteration + time.max_iterations; ++iteration) {
            last_good = solver.state();
            try {
                residual = solver.iterate(time.cfl_at(int(iteration)), target);
                // A residual 4 orders above its start is a divergence even while density
                // and pressure stay positive (the bounded corrections only slow it down).
                if (residual.relative > 1e4)
                    throw FlowDivergence("the flow diverged: the residual grew 4 orders above its "
                                         "start at iteration " +
                                             std::to_string(iteration) + " (lower the CFL number)",
                                         -1, {});
            } catch (const FlowDivergence& error) {
                on_divergence(error, iteration);
            }
            const bool done = residual.relative < target; // then the state was left as it is
            completed = done ? iteration : iteration + 1;
            const Coefficients c =
                record(iteration, 0.0, residual, 0, residual.residual_evaluations);
            if (iteration % paths.progress_every == 0 || done) {
                const double per_iteration =
                    std::chrono::duration<double>(Clock::now() - last).count() /
                    double(std::max(1LL, iteration - last_logged));
                last = Clock::now();
                last_logged = iteration;
                log("[%8.2f s] iter %6lld  res %.3e (%6.2f orders)  CX %+.5f  CY %+.5f  CZ %+.5f  "
                    "Cm_y %+.5f  "
                    "%.3f s/iter  ETA %.0f s\n",
                    elapsed(), iteration, residual.density_rms, -std::log10(residual.relative),
                    c.cx, c.cy, c.cz, c.cmy, per_iteration,
                    per_iteration * double(first_iteration + time.max_iterations - iteration));
            }
            if (paths.checkpoint_every > 0 && iteration > 0 &&
                iteration % paths.checkpoint_every == 0)
                write_checkpoint(world, mesh, checkpoint_path, checkpoint_fields(solver),
                                 checkpoint_info(iteration + 1, 0.0));
            if (done) break;
        }
        // The checkpoint's step is the number of iterations done: a restart continues there.
        write_checkpoint(world, mesh, checkpoint_path, checkpoint_fields(solver),
                         checkpoint_info(completed, 0.0));
        write_fields(world, mesh, solver, solution_path, 0.0);
        const Coefficients c = coefficients(solver, flow_case.forces);
        const double x_cp =
            flow_case.forces.reference_point_m.x -
            c.cmy * flow_case.forces.reference_length_m / (c.cz != 0.0 ? c.cz : 1.0);
        log("[%8.2f s] %s after %lld iterations: residual fell %.2f orders; CX %+.6f CY %+.6f CZ "
            "%+.6f, Cm_y %+.6f, "
            "centre of pressure x = %.4f m\n",
            elapsed(), residual.relative < target ? "converged" : "NOT converged",
            completed - first_iteration, -std::log10(residual.relative), c.cx, c.cy, c.cz, c.cmy,
            x_cp);
        log("[%8.2f s] wrote %s, %s and the history\n", elapsed(), solution_path.c_str(),
            checkpoint_path.c_str());
        report_fallbacks();
        return residual.relative < target ? 0 : 3; // 3: ended without reaching the target
    }

    // Unsteady: dual time stepping, BDF2, prescribed rigid motion of the mesh.
    const double dt = time.time_step_s;
    long long steps_done = first_iteration;
    // The checkpoint of the last completed step n (U^n, U^(n-1)), which a restart continues.
    auto write_step_checkpoint = [&](const std::vector<double>& current,
                                     const std::vector<double>& previous) {
        std::vector<CellField> fields{{"state", current, 5}};
        if (!previous.empty()) fields.push_back({"state_n", previous, 5});
        write_checkpoint(world, mesh, checkpoint_path, fields,
                         checkpoint_info(steps_done, double(steps_done) * dt));
    };
    std::unique_ptr<MeshMotion> motion;
    if (flow_case.motion.type == "spin") {
        MeshMotionSettings settings;
        settings.centre_of_mass_m = flow_case.motion.centre_of_mass_m;
        settings.rigid = constant_spin(flow_case.motion.spin_rate_rad_per_s);
        motion = std::make_unique<MeshMotion>(world, mesh, settings);
        // An invalid cell after a motion update stops the run; keep the flow first.
        motion->on_invalid_mesh = [&](const MotionReport&) {
            write_step_checkpoint(solver.state(), solver.previous_state());
        };
    }
    const std::vector<Vec3> no_displacement(motion ? motion->wall_nodes().size() : 0);
    if (first_iteration > 0) { // continue an unsteady run: rebuild the last two time levels
        std::vector<Vec3> previous_positions = mesh.mesh.nodes;
        if (motion) {
            motion->update(double(first_iteration - 1) * dt, no_displacement);
            previous_positions = mesh.mesh.nodes;
            motion->update(double(first_iteration) * dt, no_displacement);
        }
        solver.previous_state() = std::move(restart_previous_state);
        solver.restore_time_levels(dt, first_iteration, previous_positions);
    }
    log("[%8.2f s] unsteady run: %d steps of %.4g s, at most %d sub-iterations (%.1f orders), "
        "motion %s\n",
        elapsed(), time.steps, dt, time.max_subiterations, time.subiteration_drop_orders,
        flow_case.motion.type.c_str());
    const double target = std::pow(10.0, -time.subiteration_drop_orders);
    for (long long step = first_iteration; step < time.steps; ++step) {
        physical_time = double(step + 1) * dt;
        if (motion) motion->update(physical_time, no_displacement);
        solver.begin_physical_step(dt);
        ResidualReport residual;
        int sub = 0, evaluations = 0;
        for (; sub <= time.max_subiterations; ++sub) {
            last_good = solver.state();
            try {
                // After the last sub-iteration only the residual is measured.
                residual = solver.iterate(time.cfl, sub == time.max_subiterations ? 1e300 : target);
            } catch (const FlowDivergence& error) {
                write_step_checkpoint(solver.previous_state(), solver.older_state());
                solver.state() = last_good;
                write_fields(world, mesh, solver, solution_path, physical_time);
                throw CollectiveError(std::string(error.what()) + " in step " +
                                      std::to_string(step) + "; " + checkpoint_path +
                                      " holds the flow before that step (a restart repeats it), " +
                                      solution_path + " the last good sub-iteration");
            }
            evaluations += residual.residual_evaluations;
            if (residual.relative < target) break;
        }
        sub = std::min(sub, time.max_subiterations);
        solver.end_physical_step();
        steps_done = step + 1;
        const Coefficients c = record(step, physical_time, residual, sub, evaluations);
        if (step % paths.progress_every == 0 || step + 1 == time.steps) {
            const double per_step = elapsed() / double(step - first_iteration + 1);
            log("[%8.2f s] step %6lld  t %.5f s  %2d sub-iterations, %3d residuals (%.2f orders)  "
                "CX %+.5f  CZ %+.5f  Cm_y %+.5f  %.2f s/step  ETA %.0f s\n",
                elapsed(), step, physical_time, sub, evaluations, -std::log10(residual.relative),
                c.cx, c.cz, c.cmy, per_step, per_step * double(time.steps - step - 1));
        }
        if ((paths.checkpoint_every > 0 && steps_done % paths.checkpoint_every == 0) ||
            steps_done == time.steps)
            write_step_checkpoint(solver.state(), solver.previous_state());
    }
    write_fields(world, mesh, solver, solution_path, physical_time);
    log("[%8.2f s] wrote %s and the history\n", elapsed(), solution_path.c_str());
    report_fallbacks();
    return 0;
}

} // namespace spinflex::app
