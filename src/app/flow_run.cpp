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

// A flow run: the solver with what steady and unsteady runs share (output paths, the
// log, the history, checkpoints, the restart).
class FlowRun {
  public:
    FlowRun(const Communicator& world, DistributedMesh& mesh, FlowCase flow_case,
            const FlowRunPaths& paths)
        : world_(world), mesh_(mesh), case_(std::move(flow_case)), paths_(paths),
          solver_(world, mesh, case_.flow), start_(Clock::now()) {
        std::filesystem::create_directories(paths.output_directory);
        const std::filesystem::path folder(paths.output_directory);
        checkpoint_path_ = (folder / (paths.name + "_checkpoint.h5")).string();
        solution_path_ = (folder / (paths.name + ".h5")).string();
        history_path_ = (folder / (paths.name + "_history.h5")).string();
    }

    int run() {
        if (!paths_.restart_file.empty()) restart();
        open_history();
        return case_.time.unsteady ? run_unsteady() : run_steady();
    }

  private:
    template <class... Values> void log(const char* format, Values... values) const {
        if (!world_.is_root()) return;
        std::printf(format, values...);
        std::fflush(stdout);
    }
    double elapsed() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

    CheckpointInfo checkpoint_info(long long step, double t) const {
        return CheckpointInfo{step, t, solver_.residual_reference(), solver_.iteration_count(),
                              solver_.limiter_frozen()};
    }

    void restart();
    void open_history();
    Coefficients record(long long iteration, double t, const ResidualReport& residual,
                        int subiterations, int evaluations);
    void report_fallbacks() const;
    int run_steady();
    int run_unsteady();
    std::unique_ptr<MeshMotion> prescribed_motion();
    // The checkpoint of the last completed step (U^n, U^(n-1)), which a restart continues.
    void write_step_checkpoint(const std::vector<double>& current,
                               const std::vector<double>& previous);

    const Communicator& world_;
    DistributedMesh& mesh_;
    const FlowCase case_;
    const FlowRunPaths& paths_;
    FlowSolver solver_;
    const Clock::time_point start_;
    std::string checkpoint_path_, solution_path_, history_path_;
    std::unique_ptr<Hdf5File> history_file_;
    std::unique_ptr<TimeHistory> history_;
    long long first_iteration_ = 0; // iteration or physical step the run starts at
    long long steps_done_ = 0;      // unsteady: physical steps completed
    double restart_time_ = 0.0;
    std::vector<double> restart_previous_state_; // an unsteady checkpoint's U^(n-1)
};

void FlowRun::restart() {
    const TimeSettings& time = case_.time;
    const std::string& path = paths_.restart_file;
    CheckpointInfo info;
    auto fields = read_checkpoint(world_, mesh_, path, {"state", "state_n?", "limiter?"}, info);
    solver_.state() = fields.at("state");
    solver_.set_iteration_count(info.solver_iterations);
    const bool steady_checkpoint = info.time == 0.0;
    if (!time.unsteady && !steady_checkpoint)
        throw CollectiveError(path + ": a checkpoint of an unsteady run cannot start a steady one");
    if (time.unsteady && !steady_checkpoint) {
        const double dt = info.time / double(info.step);
        if (std::abs(dt - time.time_step_s) > 1e-9 * time.time_step_s) {
            char message[160];
            std::snprintf(message, sizeof message,
                          ": written with time step %.6g s, but this case has %.6g s (BDF2 "
                          "needs one constant step)",
                          dt, time.time_step_s);
            throw CollectiveError(path + message);
        }
        if (!fields.count("state_n"))
            throw CollectiveError(path + ": no state_n field (previous time level)");
        restart_previous_state_ = std::move(fields.at("state_n"));
    }
    if (!time.unsteady && fields.count("limiter"))
        solver_.set_limiter(std::move(fields.at("limiter")), info.limiter_frozen);
    // An unsteady run from a steady solution begins at step 0; otherwise continue.
    first_iteration_ = time.unsteady && steady_checkpoint ? 0 : info.step;
    restart_time_ = time.unsteady && steady_checkpoint ? 0.0 : info.time;
    if (info.residual_reference > 0.0 && !time.unsteady)
        solver_.set_residual_reference(info.residual_reference);
    log("[%8.2f s] restarted from %s at iteration/step %lld, t = %.6g s\n", elapsed(), path.c_str(),
        first_iteration_, restart_time_);
}

void FlowRun::open_history() {
    if (!world_.is_root()) return;
    // A run that continues another (restart at iteration or step > 0) continues its
    // history; a new run, also one started from another run's flow, starts a new one.
    const bool continues = first_iteration_ > 0 && std::filesystem::exists(history_path_);
    history_file_ = std::make_unique<Hdf5File>(history_path_,
                                               continues ? Hdf5Mode::read_write : Hdf5Mode::create);
    history_ = std::make_unique<TimeHistory>(
        *history_file_, "/history",
        std::vector<std::string>{"iteration", "time", "residual", "relative", "subiterations",
                                 "residual_evaluations", "cx", "cy", "cz", "cmx", "cmy", "cmz"});
    if (continues) history_->keep_rows_before(double(first_iteration_));
}

Coefficients FlowRun::record(long long iteration, double t, const ResidualReport& residual,
                             int subiterations, int evaluations) {
    const Coefficients c = coefficients(solver_, case_.forces);
    if (history_)
        history_->append(std::vector<double>{
            double(iteration), t, residual.density_rms, residual.relative, double(subiterations),
            double(evaluations), c.cx, c.cy, c.cz, c.cmx, c.cmy, c.cmz});
    return c;
}

void FlowRun::report_fallbacks() const {
    if (solver_.krylov_fallbacks() > 0)
        log("[%8.2f s] note: %lld Newton-Krylov iterations gave a non-finite step and fell "
            "back to LU-SGS (lower the CFL number if this is frequent)\n",
            elapsed(), solver_.krylov_fallbacks());
}

int FlowRun::run_steady() {
    const TimeSettings& time = case_.time;
    log("[%8.2f s] steady run: %s flux, order %d, CFL %.3g -> %.3g over %d iterations, target "
        "%.1f orders\n",
        elapsed(), case_.flow.flux.c_str(), case_.flow.order, time.cfl_start, time.cfl,
        time.cfl_ramp_iterations, time.residual_drop_orders);
    const double target = std::pow(10.0, -time.residual_drop_orders);
    const long long first = first_iteration_, last_iteration = first + time.max_iterations;
    ResidualReport residual;
    long long completed = first, last_logged = first - 1;
    auto last = Clock::now();
    std::vector<double> last_good;
    for (long long iteration = first; iteration < last_iteration; ++iteration) {
        last_good = solver_.state();
        try {
            residual = solver_.iterate(time.cfl_at(int(iteration)), target);
            // A residual 4 orders above its start is a divergence even while density and
            // pressure stay positive (the bounded corrections only slow it down).
            if (residual.relative > 1e4)
                throw FlowDivergence("the flow diverged: the residual grew 4 orders above its "
                                     "start at iteration " +
                                         std::to_string(iteration) + " (lower the CFL number)",
                                     -1, {});
        } catch (const FlowDivergence& error) {
            solver_.state() = last_good;
            write_checkpoint(world_, mesh_, checkpoint_path_, checkpoint_fields(solver_),
                             checkpoint_info(iteration, 0.0));
            write_fields(world_, mesh_, solver_, solution_path_, 0.0);
            throw CollectiveError(std::string(error.what()) + "; the last good state is in " +
                                  checkpoint_path_);
        }
        const bool done = residual.relative < target; // then the state was left as it is
        completed = done ? iteration : iteration + 1;
        const Coefficients c = record(iteration, 0.0, residual, 0, residual.residual_evaluations);
        if (iteration % paths_.progress_every == 0 || done) {
            const double per_iteration =
                std::chrono::duration<double>(Clock::now() - last).count() /
                double(std::max(1LL, iteration - last_logged));
            last = Clock::now();
            last_logged = iteration;
            log("[%8.2f s] iter %6lld  res %.3e (%6.2f orders)  CX %+.5f  CY %+.5f  CZ %+.5f  "
                "Cm_y %+.5f  %.3f s/iter  ETA %.0f s\n",
                elapsed(), iteration, residual.density_rms, -std::log10(residual.relative), c.cx,
                c.cy, c.cz, c.cmy, per_iteration,
                per_iteration * double(last_iteration - iteration));
        }
        if (paths_.checkpoint_every > 0 && iteration > 0 &&
            iteration % paths_.checkpoint_every == 0)
            write_checkpoint(world_, mesh_, checkpoint_path_, checkpoint_fields(solver_),
                             checkpoint_info(iteration + 1, 0.0));
        if (done) break;
    }
    // The checkpoint's step is the number of iterations done: a restart continues there.
    write_checkpoint(world_, mesh_, checkpoint_path_, checkpoint_fields(solver_),
                     checkpoint_info(completed, 0.0));
    write_fields(world_, mesh_, solver_, solution_path_, 0.0);
    const Coefficients c = coefficients(solver_, case_.forces);
    const ForceSettings& forces = case_.forces;
    const double x_cp =
        forces.reference_point_m.x - c.cmy * forces.reference_length_m / (c.cz != 0.0 ? c.cz : 1.0);
    const bool converged = residual.relative < target;
    log("[%8.2f s] %s after %lld iterations: residual fell %.2f orders; CX %+.6f CY %+.6f CZ "
        "%+.6f, Cm_y %+.6f, centre of pressure x = %.4f m\n",
        elapsed(), converged ? "converged" : "NOT converged", completed - first,
        -std::log10(residual.relative), c.cx, c.cy, c.cz, c.cmy, x_cp);
    log("[%8.2f s] wrote %s, %s and the history\n", elapsed(), solution_path_.c_str(),
        checkpoint_path_.c_str());
    report_fallbacks();
    return converged ? 0 : 3; // 3: ended without reaching the target
}

void FlowRun::write_step_checkpoint(const std::vector<double>& current,
                                    const std::vector<double>& previous) {
    std::vector<CellField> fields{{"state", current, 5}};
    if (!previous.empty()) fields.push_back({"state_n", previous, 5});
    write_checkpoint(world_, mesh_, checkpoint_path_, fields,
                     checkpoint_info(steps_done_, double(steps_done_) * case_.time.time_step_s));
}

std::unique_ptr<MeshMotion> FlowRun::prescribed_motion() {
    if (case_.motion.type != "spin") return nullptr;
    MeshMotionSettings settings;
    settings.centre_of_mass_m = case_.motion.centre_of_mass_m;
    settings.rigid = constant_spin(case_.motion.spin_rate_rad_per_s);
    auto motion = std::make_unique<MeshMotion>(world_, mesh_, settings);
    // An invalid cell after a motion update stops the run; keep the flow first.
    motion->on_invalid_mesh = [this](const MotionReport&) {
        write_step_checkpoint(solver_.state(), solver_.previous_state());
    };
    return motion;
}

// Dual time stepping, BDF2, on a fixed or prescribed-moving mesh.
int FlowRun::run_unsteady() {
    const TimeSettings& time = case_.time;
    const double dt = time.time_step_s;
    steps_done_ = first_iteration_;
    std::unique_ptr<MeshMotion> motion = prescribed_motion();
    const std::vector<Vec3> no_displacement(motion ? motion->wall_nodes().size() : 0);
    if (first_iteration_ > 0) { // continue an unsteady run: rebuild the last two time levels
        std::vector<Vec3> previous_positions = mesh_.mesh.nodes;
        if (motion) {
            motion->update(double(first_iteration_ - 1) * dt, no_displacement);
            previous_positions = mesh_.mesh.nodes;
            motion->update(double(first_iteration_) * dt, no_displacement);
        }
        solver_.previous_state() = std::move(restart_previous_state_);
        solver_.restore_time_levels(dt, first_iteration_, previous_positions);
    }
    log("[%8.2f s] unsteady run: %d steps of %.4g s, at most %d sub-iterations (%.1f orders), "
        "motion %s\n",
        elapsed(), time.steps, dt, time.max_subiterations, time.subiteration_drop_orders,
        case_.motion.type.c_str());
    const double target = std::pow(10.0, -time.subiteration_drop_orders);
    double physical_time = double(first_iteration_) * dt;
    std::vector<double> last_good;
    for (long long step = first_iteration_; step < time.steps; ++step) {
        physical_time = double(step + 1) * dt;
        if (motion) motion->update(physical_time, no_displacement);
        solver_.begin_physical_step(dt);
        ResidualReport residual;
        int sub = 0, evaluations = 0;
        for (; sub <= time.max_subiterations; ++sub) {
            last_good = solver_.state();
            try {
                // After the last sub-iteration only the residual is measured.
                residual =
                    solver_.iterate(time.cfl, sub == time.max_subiterations ? 1e300 : target);
            } catch (const FlowDivergence& error) {
                write_step_checkpoint(solver_.previous_state(), solver_.older_state());
                solver_.state() = last_good;
                write_fields(world_, mesh_, solver_, solution_path_, physical_time);
                throw CollectiveError(std::string(error.what()) + " in step " +
                                      std::to_string(step) + "; " + checkpoint_path_ +
                                      " holds the flow before that step (a restart repeats it), " +
                                      solution_path_ + " the last good sub-iteration");
            }
            evaluations += residual.residual_evaluations;
            if (residual.relative < target) break;
        }
        sub = std::min(sub, time.max_subiterations);
        solver_.end_physical_step();
        steps_done_ = step + 1;
        const Coefficients c = record(step, physical_time, residual, sub, evaluations);
        if (step % paths_.progress_every == 0 || step + 1 == time.steps) {
            const double per_step = elapsed() / double(step - first_iteration_ + 1);
            log("[%8.2f s] step %6lld  t %.5f s  %2d sub-iterations, %3d residuals (%.2f orders)  "
                "CX %+.5f  CZ %+.5f  Cm_y %+.5f  %.2f s/step  ETA %.0f s\n",
                elapsed(), step, physical_time, sub, evaluations, -std::log10(residual.relative),
                c.cx, c.cz, c.cmy, per_step, per_step * double(time.steps - step - 1));
        }
        if ((paths_.checkpoint_every > 0 && steps_done_ % paths_.checkpoint_every == 0) ||
            steps_done_ == time.steps)
            write_step_checkpoint(solver_.state(), solver_.previous_state());
    }
    write_fields(world_, mesh_, solver_, solution_path_, physical_time);
    log("[%8.2f s] wrote %s and the history\n", elapsed(), solution_path_.c_str());
    report_fallbacks();
    return 0;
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
    FlowRun run(world, mesh, std::move(flow_case), paths);
    return run.run();
}

} // namespace spinflex::app
