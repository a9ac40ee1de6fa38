#include "app/unsteady_run.hpp"

#include "app/stop_check.hpp"

#include "core/collective_error.hpp"
#include "core/constants.hpp"
#include "core/eigen_conversion.hpp"
#include "coupling/aeroelastic_step.hpp"
#include "coupling/moving_parts.hpp"
#include "io/checkpoint.hpp"
#include "io/hdf5_file.hpp"
#include "io/surface_series.hpp"
#include "io/time_history.hpp"
#include "mesh/quality.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <utility>

namespace spinflex::app {
namespace {

// A checkpoint's component states; none when there is no such file or it cannot be read
// (start_or_resume reads it again and reports that).
ComponentStates components_if_readable(const std::string& path) {
    if (path.empty()) return {};
    try {
        return read_checkpoint_components(path);
    } catch (const Error&) {
        return {};
    }
}

class UnsteadyRun {
  public:
    UnsteadyRun(const Communicator& world, DistributedMesh& mesh, const ConfigSection& root,
                FlowCase flow_case, const FlowRunPaths& paths);
    int run();

  private:
    double elapsed() const { return log.elapsed(); }

    void set_up_coupling(const ConfigSection& root);
    void report_motion() const;
    void start_or_resume();
    void restore_step_start(std::map<std::string, std::vector<double>>& fields,
                            const std::string& path);
    void report_initial_state(const MotionReport& initial);
    void open_history();
    void record(const StepReport& report);
    void log_progress(const StepReport& report);
    void check_convergence(const StepReport& report);
    // The flow after the step just taken, or before the step in progress (a failed or
    // interrupted one, which a restart repeats): its time levels and, where the case uses
    // them, the older level of the quadratic start and the limiter the next step relaxes.
    // (the report is also kept: the last checkpoint's, for the final log line)
    enum class Levels { after_step, before_step };
    FileWriteReport write_step_checkpoint(Levels levels, const ComponentStates& components);
    void write_surface(long long step);
    FrameCoefficients frame_coefficients();
    int stop_early(const std::string& reason);
    // A stop signal or the wall-time limit within a step: the checkpoint of the steps before.
    int stop_in_step(const std::string& reason, const ComponentStates& before);
    [[noreturn]] void fail_in_step(const std::exception& error, bool flow_diverged,
                                   const ComponentStates& before);

    const Communicator& world_;
    DistributedMesh& mesh_;
    FlowCase case_;
    const FlowRunPaths& paths_;
    FileWriteReport last_checkpoint_;
    long long last_checkpoint_step_ = -1;
    std::vector<double> unconverged_; // orders of the current run of unconverged steps
    // Steps at time.max_subiterations since the last progress line, and where the last
    // one's residual was largest (printed under that line).
    int steps_at_limit_ = 0;
    long long last_step_at_limit_ = 0;
    std::string last_limit_peak_;
    const RunLog log;
    std::optional<CoupledCase> coupled_;
    MovingParts parts_;
    const RigidMotion& rigid_;
    MeshMotion* motion_ = nullptr;
    ModalInterface* modal_ = nullptr;
    StructureParticipant* structure_ = nullptr;
    std::unique_ptr<FlowSolver> solver_;
    std::unique_ptr<AeroelasticStep> step_;
    std::unique_ptr<SurfaceSeries> surface_;
    std::unique_ptr<Hdf5File> history_file_;
    std::vector<std::unique_ptr<TimeHistory>> histories_; // /history, then /modal/*
    std::vector<std::function<void(const StepReport&)>> observers_;
    long long first_step_ = 0;
    double stepping_since_ = 0.0; // elapsed() when the steps began (for the s/step and ETA)
    bool new_run_ = true;
    MotionReport initial_motion_;
};

UnsteadyRun::UnsteadyRun(const Communicator& world, DistributedMesh& mesh,
                         const ConfigSection& root, FlowCase flow_case, const FlowRunPaths& paths)
    : world_(world), mesh_(mesh), case_(std::move(flow_case)), paths_(paths),
      log(world, paths.job_start), rigid_(parts_.rigid) {
    // A restart builds the preconditioner at its first step: the straight run must build
    // it at every checkpoint's step too, for the restart to continue bit for bit.
    const int refresh = case_.flow.preconditioner_refresh_steps;
    if (paths_.checkpoint_every % refresh != 0) {
        try {
            root.section("numerics")
                .fail("preconditioner_refresh_steps",
                      std::to_string(refresh) + " does not divide output.checkpoint_every (" +
                          std::to_string(paths_.checkpoint_every) +
                          "): a restart from a checkpoint builds the preconditioner, so the "
                          "straight run must build it at the checkpoint's step too");
        } catch (const Error& error) {
            throw CollectiveError(error.what());
        }
    }
    std::filesystem::create_directories(paths_.output_directory);
    set_up_coupling(root);
    // A restart's saved morphs spare the selections.
    const ComponentStates saved =
        coupled_ ? components_if_readable(paths_.restart_file) : ComponentStates{};
    const auto morph = saved.find("modal_morph");
    parts_ = make_moving_parts(world_, mesh_, case_, coupled_ ? &*coupled_ : nullptr,
                               morph == saved.end() ? nullptr : &morph->second);
    motion_ = parts_.motion.get(), modal_ = parts_.modal.get(), structure_ = parts_.structure.get();
    report_motion();
    // The flow solver takes the undeformed mesh; start() deforms it to eta(0) and makes
    // that the geometry at t_0.
    solver_ = std::make_unique<FlowSolver>(world_, mesh_, case_.flow);
    step_ = std::make_unique<AeroelasticStep>(
        world_, *solver_, case_.time, motion_, rigid_, modal_, structure_,
        coupled_ ? coupled_->aeroelastic : AeroelasticSettings{});
}

void UnsteadyRun::set_up_coupling(const ConfigSection& root) {
    if (!has_coupled_sections(root)) return;
    try {
        coupled_ = read_coupled_case(root, case_);
    } catch (const Error& error) {
        throw CollectiveError(error.what());
    }
    const ModalModel& modal = coupled_->structure.modal;
    log("[%8.2f s] structure '%s', %d modes:", elapsed(), modal.name.c_str(), modal.mode_count());
    for (int j = 0; j < modal.mode_count(); ++j)
        log(" %d: %.4f Hz", coupled_->aeroelastic.modes[j] + 1,
            modal.frequencies_rad_per_s[j] / (2 * constants::pi));
    log("\n");
    if (case_.motion.type == "spin")
        log("[%8.2f s] rigid motion: spin %.6g rad/s (%.4f Hz) about the body x axis through the "
            "structure's centre of mass (%.6g, %.6g, %.6g) m; the same omega drives the "
            "spinning-body terms\n",
            elapsed(), case_.motion.spin_rate_rad_per_s,
            case_.motion.spin_rate_rad_per_s / (2 * constants::pi), case_.motion.centre_of_mass_m.x,
            case_.motion.centre_of_mass_m.y, case_.motion.centre_of_mass_m.z);
}

void UnsteadyRun::report_motion() const {
    if (!modal_) return;
    log("[%8.2f s] mesh motion: %s RBF, support radius %.4g m; one morph per mode (%.2f s%s):",
        elapsed(), name(coupled_->aeroelastic.mesh_motion.rbf.basis).c_str(),
        parts_.support_radius_m, parts_.seconds_morph,
        parts_.morph_restored ? ", the selections restored from the checkpoint" : "");
    for (std::size_t j = 0; j < parts_.selections.size(); ++j)
        log(" %zu: %d points (wall error %.1e)", j + 1, parts_.selections[j].support_points,
            parts_.selections[j].max_error);
    log("\n");
}

// What the next step's start takes from earlier steps, where the case uses it: U^(n-2)
// for the quadratic extrapolation and the limiter factors the next step's are relaxed from.
// From the checkpoint when it holds them (the run continues as the straight run would),
// else the first step starts from the linear extrapolation and the live limiter.
void UnsteadyRun::restore_step_start(std::map<std::string, std::vector<double>>& fields,
                                     const std::string& path) {
    const FlowSettings& flow = solver_->settings();
    const char* differs = "(the path differs from a straight run's within the sub-iterations' "
                          "tolerance)";
    if (flow.quadratic_extrapolation) {
        if (fields.count("state_nm1"))
            solver_->older_state() = std::move(fields.at("state_nm1"));
        else
            log("[%8.2f s] %s has no state_nm1 (U^(n-2)): the first step starts from the "
                "linear extrapolation %s\n",
                elapsed(), path.c_str(), differs);
    }
    if (flow.limiter_step_relaxation < 1.0) {
        if (fields.count("limiter"))
            solver_->set_limiter(std::move(fields.at("limiter")), true); // as after its step
        else
            log("[%8.2f s] %s has no limiter factors: the first step takes the live limiter of its "
                "U^n, unrelaxed %s\n",
                elapsed(), path.c_str(), differs);
    }
}

void UnsteadyRun::start_or_resume() {
    const TimeSettings& time = case_.time;
    if (paths_.restart_file.empty()) {
        initial_motion_ = step_->start();
        return;
    }
    const std::string& path = paths_.restart_file;
    CheckpointInfo info;
    std::map<std::string, std::vector<double>> fields;
    ComponentStates components;
    try {
        fields =
            read_checkpoint(world_, mesh_, path, {"state", "state_n?", "state_nm1?", "limiter?"},
                            info, paths_.provenance.mesh_fingerprint);
        components = read_checkpoint_components(path);
    } catch (const Error& error) {
        throw CollectiveError(error.what());
    }
    std::vector<double>& state = solver_->state();
    state = fields.at("state");
    check_restart_state(*solver_, path);
    const bool steady = info.time == 0.0;
    const bool rescaled = fit_to_freestream(state, info.freestream, case_, steady, path);
    if (steady) { // a steady flow starts the run at t = 0
        log("[%8.2f s] starting from the flow of %s%s\n", elapsed(), path.c_str(),
            rescaled ? " (another free stream of the same Mach number, rescaled)" : "");
        initial_motion_ = step_->start();
        return;
    }
    const double dt = info.time / double(info.step);
    if (std::abs(dt - time.time_step_s) > 1e-9 * time.time_step_s) {
        char message[160];
        std::snprintf(message, sizeof message,
                      ": written with time step %.6g s, but this case has %.6g s (BDF2 needs one "
                      "constant step)",
                      dt, time.time_step_s);
        throw CollectiveError(path + message);
    }
    if (info.step >= time.steps)
        throw CollectiveError(path + " has " + std::to_string(info.step) +
                              " steps already, time.steps " + std::to_string(time.steps) +
                              " (the total, restarts included): raise it to continue");
    if (!fields.count("state_n"))
        throw CollectiveError(path + ": no state_n field (previous time level)");
    if (coupled_ && !components.count("structure"))
        throw CollectiveError(path + ": a checkpoint of a run without a structure cannot continue "
                                     "a coupled run (start it from a steady flow instead)");
    if (!coupled_ && components.count("structure"))
        throw CollectiveError(path + ": a checkpoint of a coupled run cannot continue a run "
                                     "without the structure");
    solver_->previous_state() = std::move(fields.at("state_n"));
    restore_step_start(fields, path);
    {
        // U^(n-1) is checked as U^n is: swap it in for the check.
        std::swap(solver_->state(), solver_->previous_state());
        check_restart_state(*solver_, path + " (state_n)");
        std::swap(solver_->state(), solver_->previous_state());
    }
    try {
        initial_motion_ = step_->resume(info.step, components);
    } catch (const Error& error) {
        throw CollectiveError(path + ": " + error.what());
    }
    first_step_ = info.step;
    new_run_ = false;
    log("[%8.2f s] restarted from %s at step %lld, t = %.6g s\n", elapsed(), path.c_str(),
        first_step_, step_->time());
    const int refresh = case_.flow.preconditioner_refresh_steps;
    if (refresh > 1 && first_step_ % refresh != 0)
        log("[%8.2f s] step %lld is not a multiple of numerics.preconditioner_refresh_steps (%d): "
            "the preconditioner is built now, where the straight run kept an older one (the same "
            "equations; the sub-iterations differ within their tolerance)\n",
            elapsed(), first_step_, refresh);
}

void UnsteadyRun::report_initial_state(const MotionReport& initial) {
    if (!coupled_) return;
    const Eigen::VectorXd eta = structure_->displacements();
    const ModalInterface::Largest largest = modal_->largest_displacement(to_vector(eta));
    log("[%8.2f s] %s: largest wall displacement %.4g m at (%.4f, %.4f, %.4f) m of the "
        "undeformed wall; smallest cell volume ratio %.4f of the undeformed mesh (cell %lld at "
        "(%.4f, %.4f, %.4f) m)\n",
        elapsed(), new_run_ ? "initial state" : "state at the restart", largest.displacement_m,
        largest.location_m.x, largest.location_m.y, largest.location_m.z, initial.min_volume_ratio,
        (long long)initial.worst_cell + 1, initial.worst_location.x, initial.worst_location.y,
        initial.worst_location.z);
    if (coupled_->aeroelastic.release_step > 0)
        log("[%8.2f s] the structure is held at its initial state for %lld steps\n", elapsed(),
            coupled_->aeroelastic.release_step);
    if (!coupled_->aeroelastic.aerodynamics)
        log("[%8.2f s] aeroelastic.aerodynamics is off: the structure sees Q = 0 (verification)\n",
            elapsed());
}

void UnsteadyRun::open_history() {
    if (!world_.is_root()) return;
    const std::string path = paths_.path("_history.h5");
    const bool continues = !new_run_ && std::filesystem::exists(path);
    history_file_ =
        std::make_unique<Hdf5File>(path, continues ? Hdf5Mode::read_write : Hdf5Mode::create);
    const std::vector<std::string> columns{"step",
                                           "time",
                                           "subiterations",
                                           "residual_evaluations",
                                           "linear_iterations",
                                           "residual_drop_orders",
                                           "force_change",
                                           "cx",
                                           "cy",
                                           "cz",
                                           "cmx",
                                           "cmy",
                                           "cmz",
                                           "cx_body",
                                           "cy_body",
                                           "cz_body",
                                           "cmx_body",
                                           "cmy_body",
                                           "cmz_body",
                                           "structural_energy",
                                           "min_volume_ratio",
                                           "seconds_motion",
                                           "seconds_flow",
                                           "seconds_coupling"};
    histories_.push_back(std::make_unique<TimeHistory>(*history_file_, "/history", columns));
    if (coupled_) {
        std::vector<std::string> modes;
        for (int mode : coupled_->aeroelastic.modes)
            modes.push_back("mode_" + std::to_string(mode + 1));
        for (const char* name :
             {"/modal/displacement", "/modal/velocity", "/modal/force", "/modal/total_force"})
            histories_.push_back(std::make_unique<TimeHistory>(*history_file_, name, modes));
    }
    if (continues) {
        histories_[0]->keep_rows_before(double(first_step_ + 1));
        for (std::size_t k = 1; k < histories_.size(); ++k)
            histories_[k]->keep_rows(histories_[0]->rows());
        return;
    }
    const Hdf5File& file = *history_file_;
    write_provenance(file, paths_.provenance);
    file.write_attribute("/", "case", paths_.name);
    file.write_attribute("/", "time_step_s", case_.time.time_step_s);
    file.write_attribute("/history", "units",
                         std::string("step: physical steps completed; time: s; force_change: max "
                                     "|dQ| / max |Q| between the last two sub-iterations; c*: "
                                     "force and moment coefficients (inertial frame, *_body: body "
                                     "frame); structural_energy: J; seconds_*: wall time of the "
                                     "step's parts, s"));
    if (!coupled_) return;
    const ModalModel& modal = coupled_->structure.modal;
    std::vector<double> hz, masses, damping, numbers;
    for (int j = 0; j < modal.mode_count(); ++j) {
        hz.push_back(modal.frequencies_rad_per_s[j] / (2 * constants::pi));
        masses.push_back(modal.generalized_masses_kg[j]);
        damping.push_back(modal.damping_ratios[j]);
        numbers.push_back(coupled_->aeroelastic.modes[j] + 1);
    }
    file.write_attribute("/modal", "mode_numbers", numbers);
    file.write_attribute("/modal", "frequencies_hz", hz);
    file.write_attribute("/modal", "generalized_masses_kg", masses);
    file.write_attribute("/modal", "damping_ratios", damping);
    file.write_attribute("/modal", "spin_rate_rad_per_s", case_.motion.spin_rate_rad_per_s);
    file.write_attribute("/modal", "units",
                         std::string("displacement: eta (modal coordinate; the mode shapes are "
                                     "in m per unit eta); velocity: eta' in 1/s; force: Q, the "
                                     "aerodynamic generalized force, N (body frame); total_force: "
                                     "Q~ = Q + 1/2 omega^T J_j omega, N"));
}

FrameCoefficients UnsteadyRun::frame_coefficients() {
    const Eigen::Matrix3d T = step_->body_to_inertial(step_->time());
    Vec3 reference = case_.forces.reference_point_m;
    if (rigid_) {
        const RigidState state = rigid_(step_->time());
        reference = rigid_position(T, reference, case_.motion.centre_of_mass_m, state.cg_offset_m);
    }
    return coefficients(*solver_, case_.forces, T, reference);
}

void UnsteadyRun::record(const StepReport& report) {
    const FrameCoefficients c = frame_coefficients();
    double energy = 0.0;
    Eigen::VectorXd total;
    if (structure_) {
        energy = structure_->energy(report.time_s);
        total = structure_->total_force(step_->generalized_forces(), report.time_s);
    }
    if (!world_.is_root()) return;
    histories_[0]->append(std::vector<double>{double(report.step),
                                              report.time_s,
                                              double(report.subiterations),
                                              double(report.residual_evaluations),
                                              double(report.linear_iterations),
                                              report.residual_drop_orders,
                                              report.force_change,
                                              c.inertial.cx,
                                              c.inertial.cy,
                                              c.inertial.cz,
                                              c.inertial.cmx,
                                              c.inertial.cmy,
                                              c.inertial.cmz,
                                              c.body.cx,
                                              c.body.cy,
                                              c.body.cz,
                                              c.body.cmx,
                                              c.body.cmy,
                                              c.body.cmz,
                                              energy,
                                              report.motion.min_volume_ratio,
                                              report.seconds_motion,
                                              report.seconds_flow,
                                              report.seconds_coupling});
    if (!structure_) return;
    histories_[1]->append(to_vector(structure_->displacements()));
    histories_[2]->append(to_vector(structure_->velocities()));
    histories_[3]->append(to_vector(step_->generalized_forces()));
    histories_[4]->append(to_vector(total));
}

void UnsteadyRun::check_convergence(const StepReport& report) {
    const TimeSettings& time = case_.time;
    if (time.max_unconverged_steps <= 0) return;
    if (report.residual_drop_orders >= time.unconverged_below_orders) {
        unconverged_.clear();
        return;
    }
    unconverged_.push_back(report.residual_drop_orders);
    if (int(unconverged_.size()) < time.max_unconverged_steps) return;
    auto text = [](double value) {
        char buffer[32];
        std::snprintf(buffer, sizeof buffer, "%.2f", value);
        return std::string(buffer);
    };
    std::string orders;
    for (double o : unconverged_)
        orders += (orders.empty() ? "" : ", ") + text(o);
    const long long first = report.step - (long long)unconverged_.size() + 1;
    throw CollectiveError(
        "the sub-iterations fell less than " + text(time.unconverged_below_orders) + " orders in " +
        std::to_string(unconverged_.size()) + " consecutive steps (steps " + std::to_string(first) +
        "-" + std::to_string(report.step) + ": " + orders +
        " orders): stopped before the flow diverges; " +
        (last_checkpoint_step_ >= 0
             ? paths_.path("_checkpoint.h5") + " holds step " +
                   std::to_string(last_checkpoint_step_) +
                   ", written before them (restart from it with more max_subiterations, a "
                   "lower CFL number or a smaller time step)"
             : std::string("no checkpoint was written in this run")) +
        " (time.max_unconverged_steps, time.unconverged_below_orders)");
}

void UnsteadyRun::log_progress(const StepReport& report) {
    const long long steps = case_.time.steps;
    if (report.step % paths_.progress_every != 0 && report.step != steps) return;
    // Per step of this run's steps: without the set-up, and in a flutter search without
    // the points before it (the log's clock is the job's).
    const double per_step =
        (elapsed() - stepping_since_) / double(std::max(1LL, report.step - first_step_));
    const Coefficients c = frame_coefficients().body;
    char modal[96] = "";
    if (structure_) {
        const Eigen::VectorXd eta = structure_->displacements();
        std::snprintf(modal, sizeof modal, "  eta_1 %+.5f  eta_2 %+.5f  dQ %.1e", eta[0],
                      eta.size() > 1 ? eta[1] : 0.0, report.force_change);
    }
    char gmres[32] = ""; // Newton-Krylov sub-iterations only
    if (report.linear_iterations > 0)
        std::snprintf(gmres, sizeof gmres, ", %3d GMRES it", report.linear_iterations);
    log("[%8.2f s] step %6lld  t %.5f s  %2d sub-its, %3d residuals%s (%.2f orders)%s  CX %+.5f  "
        "CZ %+.5f  Cm_y %+.5f  %.2f s/step  ETA %.0f s\n",
        elapsed(), report.step, report.time_s, report.subiterations, report.residual_evaluations,
        gmres, report.residual_drop_orders, modal, c.cx, c.cz, c.cmy, per_step,
        per_step * double(steps - report.step));
    if (steps_at_limit_ > 0)
        log("           %d step(s) since the last line ended at time.max_subiterations; in step "
            "%lld %s\n",
            steps_at_limit_, last_step_at_limit_, last_limit_peak_.c_str());
    steps_at_limit_ = 0;
}

FileWriteReport UnsteadyRun::write_step_checkpoint(Levels levels,
                                                   const ComponentStates& components) {
    const FlowSolver& flow = *solver_;
    const bool after = levels == Levels::after_step;
    const std::vector<double>& current = after ? flow.state() : solver_->previous_state();
    const std::vector<double>& previous =
        after ? solver_->previous_state() : solver_->older_state();
    const std::vector<double>& older = after ? solver_->older_state() : flow.oldest_state();
    const std::vector<double>& limiter =
        after ? flow.limiter_factors() : flow.previous_step_limiter();
    std::vector<CellField> fields{{"state", current, 5}};
    if (!previous.empty()) fields.push_back({"state_n", previous, 5});
    if (flow.settings().quadratic_extrapolation && older.size() == current.size())
        fields.push_back({"state_nm1", older, 5});
    if (flow.settings().limiter_step_relaxation < 1.0 && !limiter.empty())
        fields.push_back({"limiter", limiter, 5});
    const long long step = step_->step();
    CheckpointInfo info{step,
                        double(step) * case_.time.time_step_s,
                        0.0,
                        solver_->iteration_count(),
                        false,
                        0.0,
                        freestream_record(case_)};
    last_checkpoint_step_ = step_->step();
    return last_checkpoint_ = write_checkpoint(world_, mesh_, paths_.path("_checkpoint.h5"), fields,
                                               info, paths_.provenance, components);
}

void UnsteadyRun::write_surface(long long step) {
    if (!surface_) return;
    const std::vector<double> cp = solver_->pressure_coefficients();
    std::vector<CellField> node_fields;
    std::vector<double> displacement;
    if (motion_) {
        for (const Vec3& d : motion_->node_displacements())
            displacement.insert(displacement.end(), {d.x, d.y, d.z});
        node_fields.push_back({"elastic_displacement_body", displacement, 3});
    }
    surface_->write(step, step_->time(), {{"pressure_coefficient", cp, 1}}, node_fields,
                    paths_.provenance);
}

void UnsteadyRun::fail_in_step(const std::exception& error, bool flow_diverged,
                               const ComponentStates& before) {
    const std::string checkpoint = paths_.path("_checkpoint.h5");
    const std::string solution = paths_.path(".h5");
    // The state before the failed step: after a motion failure the flow still holds it;
    // within the flow step it is the step's previous time level.
    if (flow_diverged) {
        write_step_checkpoint(Levels::before_step, before);
        solver_->state() = solver_->previous_state();
    } else {
        write_step_checkpoint(Levels::after_step, before);
    }
    write_fields(world_, mesh_, *solver_, solution, step_->time(), paths_.provenance);
    throw CollectiveError(std::string(error.what()) + " in step " + std::to_string(step_->step()) +
                          "; " + checkpoint +
                          " holds the flow before that step (a restart repeats it), " + solution +
                          " too");
}

int UnsteadyRun::stop_in_step(const std::string& reason, const ComponentStates& before) {
    // The flow before the step: its previous time levels (as after a divergence).
    const FileWriteReport checkpoint = write_step_checkpoint(Levels::before_step, before);
    solver_->state() = solver_->previous_state();
    const FileWriteReport solution =
        write_fields(world_, mesh_, *solver_, paths_.path(".h5"), step_->time(), paths_.provenance);
    log("[%8.2f s] %s: stopped in step %lld of %d, which a restart repeats; wrote %s (step "
        "%lld, t = %.6g s) and %s (continue with spinflex run CASE --restart %s)\n",
        elapsed(), reason.c_str(), step_->step() + 1, case_.time.steps,
        describe(checkpoint).c_str(), step_->step(), step_->time(), describe(solution).c_str(),
        paths_.path("_checkpoint.h5").c_str());
    log_peak_memory(log, world_, mesh_.mesh);
    return kStoppedExitCode;
}

int UnsteadyRun::stop_early(const std::string& reason) {
    const FileWriteReport checkpoint = write_step_checkpoint(Levels::after_step, step_->save());
    const FileWriteReport solution =
        write_fields(world_, mesh_, *solver_, paths_.path(".h5"), step_->time(), paths_.provenance);
    log("[%8.2f s] %s: stopped after step %lld of %d (t = %.6g s); wrote %s and %s (continue "
        "with spinflex run CASE --restart %s)\n",
        elapsed(), reason.c_str(), step_->step(), case_.time.steps, step_->time(),
        describe(checkpoint).c_str(), describe(solution).c_str(),
        paths_.path("_checkpoint.h5").c_str());
    log_peak_memory(log, world_, mesh_.mesh);
    return kStoppedExitCode;
}

int UnsteadyRun::run() {
    const TimeSettings& time = case_.time;
    start_or_resume();
    report_initial_state(initial_motion_);
    open_history();
    if (paths_.fields_every > 0) {
        surface_ = std::make_unique<SurfaceSeries>(
            world_, mesh_, paths_.output_directory, paths_.name,
            coupled_ ? coupled_->aeroelastic.wall_marker : case_.forces.marker);
        if (new_run_)
            write_surface(0);
        else
            surface_->resume(first_step_);
    }
    if (new_run_ && coupled_) { // row 0: the initial state
        StepReport initial;
        initial.motion = initial_motion_;
        record(initial);
    }
    std::string stop = "";
    if (coupled_ && coupled_->aeroelastic.force_tolerance > 0) {
        const AeroelasticSettings& a = coupled_->aeroelastic;
        char text[96];
        std::snprintf(text, sizeof text, ", or Q within %.1e", a.force_tolerance);
        stop = text;
        if (a.force_stop_min_drop_orders > 0) {
            std::snprintf(text, sizeof text, " once %g orders", a.force_stop_min_drop_orders);
            stop += text;
        }
    }
    log("[%8.2f s] unsteady run: %d steps of %.4g s, at most %d sub-iterations (%.1f orders%s), "
        "motion %s%s\n",
        elapsed(), time.steps, time.time_step_s, time.max_subiterations,
        time.subiteration_drop_orders, stop.c_str(), case_.motion.type.c_str(),
        coupled_ ? ", coupled with the structure" : "");
    if (time.start.steps > 0)
        log("[%8.2f s] start: steps 1-%d with %s sub-iterations (at most %d, CFL %.4g, %.1f "
            "orders%s), then %s (CFL %.4g)\n",
            elapsed(), time.start.steps, name(time.start.pseudo_time_solver).c_str(),
            time.start.max_subiterations, time.start.cfl, time.start.subiteration_drop_orders,
            time.start.extrapolate_start ? ", from the extrapolation" : "",
            name(case_.flow.pseudo_time_solver).c_str(), time.cfl);

    observers_.push_back([this](const StepReport& r) { record(r); });
    observers_.push_back([this](const StepReport& r) {
        if (!r.at_subiteration_limit) return;
        ++steps_at_limit_;
        last_step_at_limit_ = r.step;
        last_limit_peak_ = describe(solver_->largest_density_residual());
    });
    observers_.push_back([this](const StepReport& r) { log_progress(r); });
    observers_.push_back([this](const StepReport& r) { check_convergence(r); });
    observers_.push_back([this, &time](const StepReport& r) {
        // (no checkpoint within a run of unconverged steps: the last one stays before it)
        if ((paths_.checkpoint_every > 0 && r.step % paths_.checkpoint_every == 0 &&
             unconverged_.empty()) ||
            r.step == time.steps)
            write_step_checkpoint(Levels::after_step, step_->save());
    });
    observers_.push_back([this](const StepReport& r) {
        if (paths_.fields_every > 0 && r.step % paths_.fields_every == 0) write_surface(r.step);
    });

    StopCheck stop_check(world_, paths_.max_wall_time_s, paths_.job_start);
    step_->interrupt = [&stop_check] { return stop_check.should_stop_within_step(); };
    stepping_since_ = elapsed();
    while (step_->step() < time.steps) {
        if (step_->step() > first_step_)
            if (const std::string reason = stop_check.should_stop(); !reason.empty())
                return stop_early(reason);
        const ComponentStates before = step_->save();
        StepReport report;
        try {
            report = step_->advance();
        } catch (const FlowDivergence& error) {
            fail_in_step(error, true, before);
        } catch (const InvalidMeshError& error) {
            fail_in_step(error, false, before);
        } catch (const StepInterrupted& stop) {
            return stop_in_step(stop.what(), before);
        }
        for (const auto& observer : observers_)
            observer(report);
    }
    const FileWriteReport solution =
        write_fields(world_, mesh_, *solver_, paths_.path(".h5"), step_->time(), paths_.provenance);
    log("[%8.2f s] wrote %s, %s and the history%s%s\n", elapsed(), describe(solution).c_str(),
        describe(last_checkpoint_).c_str(), surface_ ? "; wall series " : "",
        surface_ ? surface_->xdmf_path().c_str() : "");
    log_peak_memory(log, world_, mesh_.mesh);
    if (case_.flow.preconditioner_refresh_steps > 1)
        log("[%8.2f s] block preconditioner: %lld builds, %lld of them before their step (kept "
            "factors that had gone stale)\n",
            elapsed(), solver_->block_jacobian_builds(), solver_->stale_preconditioner_builds());
    if (solver_->bounded_cell_cfl_cuts() > 0)
        log("[%8.2f s] %lld Newton steps bounded a cell's correction and cut that cell's "
            "pseudo-time CFL number for the rest of its physical step (numerics."
            "bounded_cell_cfl_factor)\n",
            elapsed(), solver_->bounded_cell_cfl_cuts());
    if (solver_->krylov_fallbacks() > 0)
        log("[%8.2f s] note: %lld Newton-Krylov iterations gave a non-finite step and fell back to "
            "LU-SGS (lower the CFL number if this is frequent)\n",
            elapsed(), solver_->krylov_fallbacks());
    return 0;
}

} // namespace

int run_unsteady(const Communicator& world, DistributedMesh& mesh, const ConfigSection& root,
                 FlowCase flow_case, const FlowRunPaths& paths) {
    UnsteadyRun run(world, mesh, root, std::move(flow_case), paths);
    return run.run();
}

} // namespace spinflex::app
