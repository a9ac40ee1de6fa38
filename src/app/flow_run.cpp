#include "app/flow_run.hpp"

#include "app/stop_check.hpp"
#include "app/unsteady_run.hpp"

#include "core/collective_error.hpp"
#include "flow/flow_config.hpp"
#include "io/checkpoint.hpp"
#include "io/field_writer.hpp"
#include "io/hdf5_file.hpp"
#include "io/time_history.hpp"
#include "mesh/quality.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <memory>
#include <utility>

namespace spinflex::app {
namespace {

using Clock = std::chrono::steady_clock;

// A run's last weak_solve_window GMRES solves all ending above weak_solve_residual of their
// start residual is called out at its unconverged end: a solve that far from its tolerance
// gives a step little better than none.
constexpr std::size_t weak_solve_window = 10;
constexpr double weak_solve_residual = 0.5;

// A steady checkpoint: the state, and the limiter (frozen or not) and the state that the
// kept block preconditioner was built at (preconditioner_refresh_iterations) for an exact
// restart.
std::vector<CellField> checkpoint_fields(FlowSolver& solver,
                                         const FlowSolver::KeptPreconditioner& kept) {
    std::vector<CellField> fields{{"state", solver.state(), 5}};
    if (!solver.limiter_factors().empty())
        fields.push_back({"limiter", solver.limiter_factors(), 5});
    if (!kept.state.empty()) fields.push_back({"preconditioner_state", kept.state, 5});
    return fields;
}

// The kept preconditioner's scalars, as the component "flow_preconditioner".
ComponentStates preconditioner_component(const FlowSolver::KeptPreconditioner& kept) {
    if (kept.state.empty()) return {};
    ComponentState state;
    state.put("cfl", {kept.cfl});
    state.put("age", {double(kept.age)});
    state.put("last_relative_residual", {kept.last_relative});
    return {{"flow_preconditioner", state}};
}

// The Anderson history (numerics.anderson_depth) for a checkpoint: its vectors as one cell
// field (per owned cell, vector after vector: the cell's 5 state values, then its 5 limiter
// values when the limiter is accelerated too) and, as the component "flow_anderson", the
// depth, the vector count, that layout and the Gram matrix.
struct AccelerationRecord {
    std::vector<double> field;
    int components = 0;
    ComponentState state;
};

AccelerationRecord acceleration_record(const FlowSolver& solver) {
    const AndersonAcceleration* anderson = solver.acceleration();
    AccelerationRecord record;
    if (!anderson || anderson->history_vectors() == 0) return record;
    const std::size_t owned = std::size_t(solver.mesh().owned_cell_count);
    const bool limiter = solver.acceleration_with_limiter();
    const std::size_t per_cell = limiter ? 10 : 5;
    const int count = anderson->history_vectors();
    record.components = int(per_cell) * count;
    record.field.resize(owned * per_cell * std::size_t(count));
    double* out = record.field.data();
    for (std::size_t i = 0; i < owned; ++i)
        for (int v = 0; v < count; ++v)
            for (std::size_t k = 0; k < per_cell; ++k)
                *out++ = anderson->history_value(v, per_cell * i + k);
    record.state.put("depth", {double(solver.settings().anderson_depth)});
    record.state.put("vectors", {double(count)});
    record.state.put("with_limiter", {limiter ? 1.0 : 0.0});
    record.state.put("gram", anderson->history_gram());
    return record;
}

// The history back from a checkpoint's field (local cells, owned first) and component.
AndersonHistory acceleration_history(const std::vector<double>& field, std::size_t owned,
                                     const ComponentState& state, bool& limiter) {
    const std::string component = "flow_anderson";
    limiter = state.scalar(component, "with_limiter") != 0.0;
    const std::size_t count = std::size_t(state.scalar(component, "vectors"));
    const std::size_t per_cell = limiter ? 10 : 5;
    if (count < 2 || field.size() < owned * per_cell * count)
        throw CollectiveError("checkpoint: the anderson_history field does not hold the " +
                              std::to_string(count) + " vectors its component names");
    AndersonHistory history;
    history.gram = state.get(component, "gram");
    history.vectors.assign(count, std::vector<double>(owned * per_cell));
    for (std::size_t i = 0; i < owned; ++i)
        for (std::size_t v = 0; v < count; ++v)
            std::copy_n(&field[(i * count + v) * per_cell], per_cell,
                        &history.vectors[v][per_cell * i]);
    return history;
}

// A steady flow run: the solver with its output paths, log, history, checkpoints and
// restart.
class FlowRun {
  public:
    FlowRun(const Communicator& world, DistributedMesh& mesh, FlowCase flow_case,
            const FlowRunPaths& paths)
        : world_(world), mesh_(mesh), case_(std::move(flow_case)), paths_(paths),
          solver_(world, mesh, case_.flow), cfl_(case_.time.steady_cfl),
          log(world, paths.job_start) {
        std::filesystem::create_directories(paths.output_directory);
        checkpoint_path_ = paths.path("_checkpoint.h5");
        solution_path_ = paths.path(".h5");
        history_path_ = paths.path("_history.h5");
    }

    int run() {
        if (!paths_.restart_file.empty()) restart();
        open_history();
        return run_steady();
    }

  private:
    double elapsed() const { return log.elapsed(); }

    CheckpointInfo checkpoint_info(long long step, double t) const {
        return CheckpointInfo{step,
                              t,
                              solver_.residual_reference(),
                              solver_.iteration_count(),
                              solver_.limiter_frozen(),
                              solver_.second_order_residual_reference(),
                              freestream_record(case_),
                              cfl_.adaptive_value(),
                              cfl_.last_residual(),
                              cfl_.last_second_order(),
                              cfl_.level_iterations(),
                              solver_.limiter_stall().first,
                              solver_.limiter_stall().second};
    }

    void restart();
    void open_history();
    void log_freeze(long long iteration, const ResidualReport& residual) const;
    Coefficients record(long long iteration, const ResidualReport& residual);
    void report_fallbacks() const;
    int run_steady();
    bool refreeze_limiter(long long iteration);
    void refreeze_after_iteration();
    void accelerate(bool frozen_newton, const std::vector<double>& started_from,
                    const std::vector<double>& limiter_started_from);
    int stop_early(const std::string& reason, long long completed);
    FileWriteReport write_checkpoint_now(long long step) {
        const FlowSolver::KeptPreconditioner kept = solver_.kept_preconditioner();
        std::vector<CellField> fields = checkpoint_fields(solver_, kept);
        ComponentStates components = preconditioner_component(kept);
        const AccelerationRecord acceleration = acceleration_record(solver_);
        if (!acceleration.field.empty()) {
            fields.push_back({"anderson_history", acceleration.field, acceleration.components});
            components["flow_anderson"] = acceleration.state;
        }
        return write_checkpoint(world_, mesh_, checkpoint_path_, fields, checkpoint_info(step, 0.0),
                                paths_.provenance, components);
    }

    const Communicator& world_;
    DistributedMesh& mesh_;
    const FlowCase case_;
    const FlowRunPaths& paths_;
    FlowSolver solver_;
    int refreezes_ = 0;
    long long iteration_checks_ = 0, iteration_refreezes_ = 0; // refreeze_after_iteration
    long long newton_iterations_ = 0;      // of this run (a restart counts its own)
    long long accelerated_iterations_ = 0; // of this run: states Anderson replaced
    CflControl cfl_;
    double last_cfl_ = 0.0; // the CFL number of the last iteration
    // The Newton-Krylov iterations' GMRES solves since the last progress line: their number,
    // iterations and the largest relative residual one ended at (for the line).
    struct LinearSolves {
        int solves = 0;
        long long iterations = 0;
        double largest_residual = 0.0;
    } linear_since_line_;
    std::string linear_solves_text();
    // The relative residuals the last Newton-Krylov iterations' GMRES solves ended at (at
    // most weak_solve_window of them): all above weak_solve_residual at a run's unconverged
    // end says the linear solves, not the nonlinear iteration, held it back.
    std::deque<double> recent_linear_residuals_;
    void note_weak_linear_solves() const;
    const RunLog log;
    std::string checkpoint_path_, solution_path_, history_path_;
    std::unique_ptr<Hdf5File> history_file_;
    std::unique_ptr<TimeHistory> history_;
    long long first_iteration_ = 0; // the iteration the run starts at
};

void FlowRun::restart() {
    const std::string& path = paths_.restart_file;
    CheckpointInfo info;
    auto fields = read_checkpoint(
        world_, mesh_, path, {"state", "limiter?", "preconditioner_state?", "anderson_history?"},
        info, paths_.provenance.mesh_fingerprint);
    if (info.time != 0.0)
        throw CollectiveError(path + ": a checkpoint of an unsteady run cannot start a steady one");
    std::vector<double>& state = solver_.state();
    state = fields.at("state");
    check_restart_state(solver_, path);
    if (fit_to_freestream(state, info.freestream, case_, true, path))
        log("[%8.2f s] %s: the flow of another free stream of the same Mach number, rescaled\n",
            elapsed(), path.c_str());
    solver_.set_iteration_count(info.solver_iterations);
    if (fields.count("limiter"))
        // A case without freeze_limiter_after_orders evaluates the limiter live, also from
        // a checkpoint whose limiter was frozen (e.g. to converge the unfrozen problem).
        solver_.set_limiter(std::move(fields.at("limiter")),
                            info.limiter_frozen && case_.flow.freeze_limiter_after_orders > 0.0);
    first_iteration_ = info.step;
    if (info.residual_reference > 0.0) solver_.set_residual_reference(info.residual_reference);
    solver_.set_second_order_residual_reference(info.second_order_residual_reference);
    solver_.set_limiter_stall(info.limiter_stall_least, int(info.limiter_stall_iterations));
    cfl_.restore(info.cfl, info.cfl_last_residual, info.cfl_last_second_order,
                 int(info.cfl_level_iterations));
    // The components, read once for the two that need them.
    const ComponentStates components =
        fields.count("anderson_history") || fields.count("preconditioner_state")
            ? read_checkpoint_components(path)
            : ComponentStates{};
    if (fields.count("anderson_history") && case_.flow.anderson_depth > 0) {
        const auto found = components.find("flow_anderson");
        if (found == components.end())
            throw CollectiveError(path + ": an anderson_history field without its "
                                         "/components/flow_anderson (a damaged checkpoint)");
        const int depth = int(found->second.scalar("flow_anderson", "depth"));
        if (depth == case_.flow.anderson_depth) {
            bool limiter = false;
            AndersonHistory history = acceleration_history(fields.at("anderson_history"),
                                                           std::size_t(mesh_.mesh.owned_cell_count),
                                                           found->second, limiter);
            solver_.restore_acceleration(std::move(history), limiter);
        } else
            log("[%8.2f s] %s: its Anderson history of depth %d is not kept (anderson_depth %d "
                "here): the acceleration starts afresh\n",
                elapsed(), path.c_str(), depth, case_.flow.anderson_depth);
    }
    if (fields.count("preconditioner_state") && case_.flow.preconditioner_refresh_iterations > 1) {
        // The factors a straight run would use in its next iteration, built again.
        const auto found = components.find("flow_preconditioner");
        if (found == components.end())
            throw CollectiveError(path + ": a preconditioner_state field without its "
                                         "/components/flow_preconditioner (a damaged checkpoint)");
        const ComponentState& kept_scalars = found->second;
        FlowSolver::KeptPreconditioner kept;
        kept.state = std::move(fields.at("preconditioner_state"));
        kept.cfl = kept_scalars.scalar("flow_preconditioner", "cfl");
        kept.age = int(kept_scalars.scalar("flow_preconditioner", "age"));
        kept.last_relative = kept_scalars.scalar("flow_preconditioner", "last_relative_residual");
        solver_.restore_preconditioner(kept);
    }
    log("[%8.2f s] restarted from %s at iteration %lld\n", elapsed(), path.c_str(),
        first_iteration_);
}

void FlowRun::open_history() {
    if (!world_.is_root()) return;
    // A run that continues another (restart at iteration > 0) continues its history; a
    // new run starts a new one.
    const bool continues = first_iteration_ > 0 && std::filesystem::exists(history_path_);
    history_file_ = std::make_unique<Hdf5File>(history_path_,
                                               continues ? Hdf5Mode::read_write : Hdf5Mode::create);
    history_ = std::make_unique<TimeHistory>(
        *history_file_, "/history",
        std::vector<std::string>{"iteration", "time", "residual", "relative", "subiterations",
                                 "residual_evaluations", "cx", "cy", "cz", "cmx", "cmy", "cmz",
                                 "cl", "cd", "cfl", "linear_iterations", "linear_residual"});
    if (continues) history_->keep_rows_before(double(first_iteration_));
    if (!continues) write_provenance(*history_file_, paths_.provenance);
}

Coefficients FlowRun::record(long long iteration, const ResidualReport& residual) {
    // The forces of the state whose residual this row reports (no extra residual).
    const Coefficients c = coefficients(solver_, case_.forces, FlowSolver::Surface::last_evaluated);
    const WindCoefficients w = wind_axes(c, case_.flow.freestream.velocity);
    if (history_)
        history_->append(std::vector<double>{
            double(iteration), 0.0, residual.density_rms, residual.relative, 0.0,
            double(residual.residual_evaluations), c.cx, c.cy, c.cz, c.cmx, c.cmy, c.cmz, w.cl,
            w.cd, last_cfl_, double(residual.linear_iterations), residual.linear_residual});
    return c;
}

// "GMRES 14.5 it to 4.9e-02  ": the mean iterations of the GMRES solves since the last
// progress line and the largest relative residual one ended at (empty without a solve);
// starts the count again.
std::string FlowRun::linear_solves_text() {
    LinearSolves& linear = linear_since_line_;
    char text[64] = "";
    if (linear.solves > 0)
        std::snprintf(text, sizeof text, "GMRES %.1f it to %.1e  ",
                      double(linear.iterations) / linear.solves, linear.largest_residual);
    linear = {};
    return text;
}

void FlowRun::note_weak_linear_solves() const {
    const std::deque<double>& recent = recent_linear_residuals_;
    if (recent.size() < weak_solve_window) return;
    const auto [least, largest] = std::minmax_element(recent.begin(), recent.end());
    if (*least <= weak_solve_residual) return;
    const FlowSettings& flow = case_.flow;
    log("[%8.2f s] note: the GMRES solves of the last %zu Newton-Krylov iterations ended at "
        "%.2f-%.2f of their start residual (numerics.krylov_tolerance %g, krylov_iterations "
        "%d): the linear solves held the run back; raise krylov_iterations or lower the CFL "
        "number\n",
        elapsed(), recent.size(), *least, *largest, flow.krylov_tolerance, flow.krylov_iterations);
}

// Which of the two freezes acted: the drop (freeze_limiter_after_orders) or the stall.
void FlowRun::log_freeze(long long iteration, const ResidualReport& residual) const {
    const int stall = case_.flow.freeze_limiter_after_stall_iterations;
    const double drop =
        -std::log10(residual.density_rms / solver_.second_order_residual_reference());
    if (stall > 0 && solver_.limiter_stall().second >= stall)
        log("[%8.2f s] iter %6lld  the limiter froze after %d iterations without a new low of "
            "the second-order residual, %.2f orders %s its first "
            "(freeze_limiter_after_stall_iterations)\n",
            elapsed(), iteration, stall, std::abs(drop), drop < 0.0 ? "above" : "below");
    else
        log("[%8.2f s] iter %6lld  the limiter froze %.2f orders below the first second-order "
            "residual (freeze_limiter_after_orders)\n",
            elapsed(), iteration, drop);
}

// The frozen problem has converged: refreeze the limiter at its solution unless no factor
// would move by the tolerance (then the run has converged). True if the limiter changed
// (and the run goes on).
bool FlowRun::refreeze_limiter(long long iteration) {
    const FlowSettings& flow = case_.flow;
    if (!(flow.limiter_refreeze_tolerance > 0.0) || !solver_.limiter_frozen()) return false;
    const double change =
        solver_.refreeze_limiter(flow.limiter_refreeze_relaxation, flow.limiter_refreeze_tolerance);
    const bool refrozen = change >= flow.limiter_refreeze_tolerance;
    ++refreezes_;
    log("[%8.2f s] iter %6lld  the frozen problem converged (limiter check %d): the limiter of "
        "its state moves a factor by %.3e (tolerance %.3g): %s\n",
        elapsed(), iteration, refreezes_, change, flow.limiter_refreeze_tolerance,
        refrozen ? "refrozen, converging again" : "the limiter is converged too");
    return refrozen;
}

// limiter_refreeze_every_iteration: from the freeze on, each iteration that has not
// converged moves the frozen factors toward the limiter of its new state (none moves if no
// factor would by the tolerance), so the limiter settles while Newton converges. Measured
// (docs/performance.md, session 16): the coarse missile in 0.80 of the time; the moves
// started an order below the freeze's residual or after the first converged check saved
// about half as much; the medium missile, frozen at 2 orders where its frozen problem
// stalls anyway, diverged with them (its case file keeps the checks at converged states).
void FlowRun::refreeze_after_iteration() {
    const FlowSettings& flow = case_.flow;
    if (!flow.limiter_refreeze_every_iteration || !solver_.limiter_frozen()) return;
    ++iteration_checks_;
    if (solver_.refreeze_limiter(flow.limiter_refreeze_relaxation,
                                 flow.limiter_refreeze_tolerance) >=
        flow.limiter_refreeze_tolerance)
        ++iteration_refreezes_;
}

// numerics.anderson_depth: the Newton-Krylov iterations of the frozen second-order problem
// at the CFL number's final value (the ramp's end, or the adaptive maximum), each
// accelerated with the ones before it (Anderson). Another CFL number is another map: the
// history is forgotten there (on the coarse missile, whose adaptive CFL is cut after a
// rise, accelerating below the maximum took 308 iterations instead of 293; at it, 288;
// depth 5, docs/performance.md session 27).
void FlowRun::accelerate(bool frozen_newton, const std::vector<double>& started_from,
                         const std::vector<double>& limiter_started_from) {
    if (case_.flow.anderson_depth <= 0) return;
    const CflSettings& cfl = case_.time.steady_cfl;
    if (!frozen_newton || last_cfl_ != (cfl.adaptive ? cfl.maximum : cfl.ramp_end)) {
        solver_.reset_acceleration();
        return;
    }
    accelerated_iterations_ += solver_.accelerate(started_from, limiter_started_from);
}

void FlowRun::report_fallbacks() const {
    if (solver_.krylov_fallbacks() > 0)
        log("[%8.2f s] note: %lld Newton-Krylov iterations gave a non-finite step and fell "
            "back to LU-SGS (lower the CFL number if this is frequent)\n",
            elapsed(), solver_.krylov_fallbacks());
}

int FlowRun::run_steady() {
    const TimeSettings& time = case_.time;
    const CflSettings& cfl = time.steady_cfl;
    log("[%8.2f s] steady run: %s flux, order %d, CFL %.3g -> %.3g over %d iterations, target "
        "%.1f orders\n",
        elapsed(), case_.flow.flux.c_str(), case_.flow.order, cfl.start, cfl.ramp_end,
        cfl.ramp_iterations, time.residual_drop_orders);
    if (cfl.adaptive)
        log("[%8.2f s] then in the Newton-Krylov iterations an adaptive CFL within [%.3g, %.3g] "
            "(x%.3g after a falling residual, x%.3g after a rising one)\n",
            elapsed(), cfl.minimum, cfl.maximum, cfl.growth, cfl.cut);
    const double target = std::pow(10.0, -time.residual_drop_orders);
    // max_iterations counts from the start of the run a restart continues (as steps do).
    const long long first = first_iteration_, last_iteration = time.max_iterations;
    if (first >= last_iteration)
        throw CollectiveError(paths_.restart_file + " has " + std::to_string(first) +
                              " iterations already, time.max_iterations " +
                              std::to_string(last_iteration) +
                              " (the total, restarts included): raise it to continue");
    StopCheck stop(world_, paths_.max_wall_time_s, paths_.job_start);
    ResidualReport residual;
    long long completed = first, last_logged = first - 1;
    auto last = Clock::now();
    std::vector<double> last_good;
    bool refrozen = false; // the limiter moved after the last converged iteration
    for (long long iteration = first; iteration < last_iteration; ++iteration) {
        last_good = std::as_const(solver_).state();
        bool newton = false, frozen_before = false;
        try {
            newton = solver_.newton_krylov_now();
            last_cfl_ = cfl_.current(iteration, newton);
            frozen_before = solver_.limiter_frozen();
            residual = solver_.iterate(last_cfl_, target);
            if (!frozen_before && solver_.limiter_frozen()) log_freeze(iteration, residual);
            newton_iterations_ += newton && !residual.converged;
            cfl_.observe(iteration, residual.density_rms, residual.second_order, newton);
            // A residual 4 orders above its start is a divergence even while density and
            // pressure stay positive (the bounded corrections only slow it down).
            if (residual.relative > 1e4)
                throw FlowDivergence("the flow diverged: the residual grew 4 orders above its "
                                     "start at iteration " +
                                         std::to_string(iteration) + " (lower the CFL number)",
                                     -1, {});
        } catch (const FlowDivergence& error) {
            solver_.state() = last_good;
            write_checkpoint_now(iteration);
            write_fields(world_, mesh_, solver_, solution_path_, 0.0, paths_.provenance);
            throw CollectiveError(std::string(error.what()) + "; the last good state is in " +
                                  checkpoint_path_);
        }
        bool done = residual.relative < target; // then the state was left as it is
        // A second-order run whose first-order start has converged goes on to second
        // order at once: the first-order state is no answer (the run ended "converged"
        // with it, a lambda-shock wing's CL 6 % off), and the start's remaining iterations
        // would gain nothing.
        if (done && !residual.second_order && case_.flow.order == 2) {
            solver_.end_first_order_start();
            done = false;
            log("[%8.2f s] iter %6lld  the first-order start converged (%.2f orders): second "
                "order from the next iteration (first_order_iterations %d not reached)\n",
                elapsed(), iteration, -std::log10(residual.relative),
                case_.flow.first_order_iterations);
        }
        refrozen = false;
        completed = done ? iteration : iteration + 1;
        const Coefficients c = record(iteration, residual);
        if (residual.linear_iterations > 0) {
            recent_linear_residuals_.push_back(residual.linear_residual);
            if (recent_linear_residuals_.size() > weak_solve_window)
                recent_linear_residuals_.pop_front();
            LinearSolves& linear = linear_since_line_;
            ++linear.solves;
            linear.iterations += residual.linear_iterations;
            linear.largest_residual = std::max(linear.largest_residual, residual.linear_residual);
        }
        if (iteration % paths_.progress_every == 0 || done) {
            const double per_iteration =
                std::chrono::duration<double>(Clock::now() - last).count() /
                double(std::max(1LL, iteration - last_logged));
            last = Clock::now();
            last_logged = iteration;
            const WindCoefficients w = wind_axes(c, case_.flow.freestream.velocity);
            log("[%8.2f s] iter %6lld  res %.3e (%6.2f orders)  CX %+.5f  CY %+.5f  CZ %+.5f  "
                "Cm_y %+.5f  CL %+.5f  CD %+.5f  CFL %.3g  %s%.3f s/iter  ETA %.0f s\n",
                elapsed(), iteration, residual.density_rms, -std::log10(residual.relative), c.cx,
                c.cy, c.cz, c.cmy, w.cl, w.cd, last_cfl_, linear_solves_text().c_str(),
                per_iteration, per_iteration * double(last_iteration - iteration));
        }
        if (!done) {
            // The limiter refrozen after every iteration moves with the state: accelerated
            // with it.
            const bool moving_limiter = case_.flow.anderson_depth > 0 &&
                                        case_.flow.limiter_refreeze_every_iteration &&
                                        solver_.limiter_frozen();
            const std::vector<double> limiter_before =
                moving_limiter ? solver_.limiter_factors() : std::vector<double>{};
            refreeze_after_iteration();
            accelerate(newton && frozen_before && residual.second_order, last_good, limiter_before);
        }
        // After the refreeze: a restart from this checkpoint continues bit for bit.
        if (paths_.checkpoint_every > 0 && iteration > 0 &&
            iteration % paths_.checkpoint_every == 0)
            write_checkpoint_now(iteration + 1);
        if (done && refreeze_limiter(iteration))
            done = false, refrozen = true, completed = iteration + 1;
        if (done) break;
        if (iteration + 1 < last_iteration)
            if (const std::string reason = stop.should_stop(); !reason.empty())
                return stop_early(reason, completed);
    }
    // The checkpoint's step is the number of iterations done: a restart continues there.
    const FileWriteReport checkpoint = write_checkpoint_now(completed);
    const FileWriteReport solution =
        write_fields(world_, mesh_, solver_, solution_path_, 0.0, paths_.provenance);
    const Coefficients c = coefficients(solver_, case_.forces);
    const ForceSettings& forces = case_.forces;
    const double x_cp =
        forces.reference_point_m.x - c.cmy * forces.reference_length_m / (c.cz != 0.0 ? c.cz : 1.0);
    // A refreeze in the last allowed iteration leaves a problem not yet converged again.
    const bool converged = residual.relative < target && !refrozen;
    const WindCoefficients w = wind_axes(c, case_.flow.freestream.velocity);
    log("[%8.2f s] %s after %lld iterations: residual fell %.2f orders; CX %+.6f CY %+.6f CZ "
        "%+.6f, Cm_y %+.6f, centre of pressure x = %.4f m; wind axes CL %+.6f CD %+.6f\n",
        elapsed(), converged ? "converged" : "NOT converged", completed - first,
        -std::log10(residual.relative), c.cx, c.cy, c.cz, c.cmy, x_cp, w.cl, w.cd);
    log("[%8.2f s] wrote %s, %s and the history\n", elapsed(), describe(solution).c_str(),
        describe(checkpoint).c_str());
    log_peak_memory(log, world_, mesh_.mesh);
    if (!converged) {
        char reached[160];
        if (refrozen)
            std::snprintf(reached, sizeof reached,
                          "with the limiter just refrozen, its new problem not yet converged");
        else
            std::snprintf(reached, sizeof reached,
                          "before the %.1f orders of time.residual_drop_orders",
                          time.residual_drop_orders);
        log("[%8.2f s] note: time.max_iterations %lld came %s (the result is written; raise "
            "max_iterations and continue with --restart %s)\n",
            elapsed(), last_iteration, reached, checkpoint_path_.c_str());
        log("[%8.2f s] %s\n", elapsed(), describe(solver_.largest_density_residual()).c_str());
        note_weak_linear_solves();
    }
    if (iteration_checks_ > 0)
        log("[%8.2f s] the limiter was checked after %lld unconverged iterations of the frozen "
            "phase and refrozen after %lld of them (limiter_refreeze_every_iteration)\n",
            elapsed(), iteration_checks_, iteration_refreezes_);
    if (case_.flow.anderson_depth > 0)
        log("[%8.2f s] Anderson acceleration (depth %d) combined %lld of the frozen phase's "
            "iterations with the ones before them (anderson_depth)\n",
            elapsed(), case_.flow.anderson_depth, accelerated_iterations_);
    if (case_.flow.preconditioner_refresh_iterations > 1)
        log("[%8.2f s] the block preconditioner was built %lld times for %lld Newton iterations "
            "(kept up to %d, preconditioner_refresh_iterations)\n",
            elapsed(), solver_.block_jacobian_builds(), newton_iterations_,
            case_.flow.preconditioner_refresh_iterations);
    report_fallbacks();
    return converged || !paths_.require_convergence ? 0 : 3; // 3: asked for and not reached
}

int FlowRun::stop_early(const std::string& reason, long long completed) {
    const FileWriteReport checkpoint = write_checkpoint_now(completed);
    const FileWriteReport solution =
        write_fields(world_, mesh_, solver_, solution_path_, 0.0, paths_.provenance);
    log("[%8.2f s] %s: stopped after %lld iterations, before convergence; wrote %s and %s "
        "(continue with spinflex run CASE --restart %s)\n",
        elapsed(), reason.c_str(), completed, describe(checkpoint).c_str(),
        describe(solution).c_str(), checkpoint_path_.c_str());
    log_peak_memory(log, world_, mesh_.mesh);
    return kStoppedExitCode;
}

// The force coefficients need a marker of the mesh; without a forces section they are
// per 1 m^2 and 1 m about the origin, which is said.
void check_forces(const Communicator& world, const Mesh& mesh, const FlowCase& c) {
    std::string names;
    bool found = false;
    for (const std::string& marker : mesh.marker_names) {
        names += (names.empty() ? "" : ", ") + marker;
        found = found || marker_matches(marker, c.forces.marker);
    }
    if (!found)
        throw CollectiveError("forces.marker '" + c.forces.marker +
                              "' names no marker of the mesh (markers: " + names + ")");
    if (!c.has_forces && world.is_root())
        std::printf("note: no forces section: the coefficients are of the '%s' markers per 1 m^2 "
                    "and 1 m, moments about the origin\n",
                    c.forces.marker.c_str());
}

void log_freestream(const Communicator& world, const FlowCase& c) {
    if (!world.is_root()) return;
    const Primitive& q = c.flow.freestream;
    const double speed = norm(q.velocity);
    if (c.from_flutter_point) {
        const FlutterPoint& f = c.flutter_point;
        std::printf("free stream from the flutter point M %.4g, speed index %.4g, mass ratio %.5g "
                    "(wing mass %.5g kg, cone volume %.6g m^3, omega_alpha %.5g rad/s):\n",
                    f.mach, f.speed_index, f.mass_ratio, f.wing_mass_kg,
                    c.flutter_freestream.cone_volume_m3, f.torsion_frequency_rad_per_s);
    }
    std::printf("free stream: M %.4g, V %.5g m/s, rho %.6g kg/m^3, p %.6g Pa, T %.5g K, dynamic "
                "pressure %.6g Pa\n",
                c.mach, speed, q.density, q.pressure, c.temperature_K,
                0.5 * q.density * speed * speed);
    std::fflush(stdout);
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
    log_freestream(world, flow_case);
    check_forces(world, mesh.mesh, flow_case);
    if (flow_case.time.unsteady)
        return run_unsteady(world, mesh, root, std::move(flow_case), paths);
    FlowRun run(world, mesh, std::move(flow_case), paths);
    return run.run();
}

} // namespace spinflex::app
