#include "coupling/aeroelastic_step.hpp"

#include "core/eigen_conversion.hpp"
#include "core/error.hpp"

#include <chrono>
#include <cmath>
#include <limits>

namespace spinflex {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

// max_j |a_j - b_j| / max_j |a_j| (0 when both vanish).
double relative_change(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
    const double scale = a.cwiseAbs().maxCoeff();
    const double change = (a - b).cwiseAbs().maxCoeff();
    if (scale == 0.0) return change == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
    return change / scale;
}

} // namespace

AeroelasticStep::AeroelasticStep(const Communicator& communicator, FlowSolver& flow,
                                 const TimeSettings& time, MeshMotion* motion, RigidMotion rigid,
                                 const ModalInterface* modal, StructureParticipant* structure,
                                 AeroelasticSettings settings)
    : communicator_(communicator), flow_(flow), time_(time), dt_(time.time_step_s), motion_(motion),
      rigid_(std::move(rigid)), modal_(modal), structure_(structure),
      settings_(std::move(settings)), pseudo_time_solver_(flow.settings().pseudo_time_solver),
      extrapolate_start_(flow.settings().extrapolate_start) {
    if ((modal_ == nullptr) != (structure_ == nullptr))
        throw Error("aeroelastic step: the modal interface and the structure go together");
    if (structure_ && !motion_) throw Error("aeroelastic step: a structure needs mesh motion");
    const int modes = structure_ ? structure_->modes() : 0;
    forces_ = Eigen::VectorXd::Zero(modes);
    mesh_eta_ = mesh_eta_previous_ =
        structure_ ? structure_->displacements() : Eigen::VectorXd::Zero(0);
}

Eigen::Matrix3d AeroelasticStep::body_to_inertial(double time) const {
    if (!rigid_) return Eigen::Matrix3d::Identity();
    return spinflex::body_to_inertial(rigid_(time).attitude);
}

MotionReport AeroelasticStep::move_mesh(double time, const Eigen::VectorXd& eta) {
    mesh_time_ = time;
    if (modal_) return motion_->update_modal(time, to_vector(eta));
    return motion_->update(time, std::vector<Vec3>(motion_->wall_nodes().size()));
}

Eigen::VectorXd AeroelasticStep::measure_generalized_forces() {
    if (!modal_) return {};
    if (!settings_.aerodynamics) return Eigen::VectorXd::Zero(modal_->mode_count());
    const std::vector<double>& pressure = flow_.surface_pressure();
    return modal_->generalized_forces(flow_.mesh(), pressure, flow_.settings().freestream.pressure,
                                      body_to_inertial(mesh_time_));
}

MotionReport AeroelasticStep::start() {
    MotionReport report;
    if (motion_) {
        report = move_mesh(0.0, mesh_eta_);
        flow_.set_reference_geometry();
    }
    step_ = 0;
    forces_ = measure_generalized_forces();
    return report;
}

MotionReport AeroelasticStep::resume(long long step, const ComponentStates& components) {
    if (step < 1) throw Error("aeroelastic step: resume after at least one step");
    step_ = step;
    std::vector<Vec3> previous_positions = flow_.mesh().nodes;
    MotionReport report;
    if (structure_) {
        const ComponentState& motion = components.at("motion");
        mesh_eta_previous_ = to_eigen(motion.get("motion", "eta_previous"));
        mesh_eta_ = to_eigen(motion.get("motion", "eta"));
        forces_ = to_eigen(motion.get("motion", "generalized_forces"));
        if (mesh_eta_.size() != structure_->modes() || forces_.size() != structure_->modes())
            throw Error("checkpoint: the saved modal displacements are of another number of "
                        "modes than this case's");
        structure_->restore(components.at("structure"));
    }
    if (motion_) {
        move_mesh(double(step - 1) * dt_, mesh_eta_previous_);
        previous_positions = flow_.mesh().nodes;
        report = move_mesh(double(step) * dt_, mesh_eta_);
    }
    flow_.restore_time_levels(dt_, step, previous_positions);
    return report;
}

void AeroelasticStep::release_if_due() {
    if (structure_ && !structure_->released() && step_ >= settings_.release_step)
        structure_->release(time(), forces_);
}

StepReport AeroelasticStep::advance() {
    StepReport report;
    const double t_next = double(step_ + 1) * dt_;
    report.time_s = t_next;

    // 1. structure: predictor (rank 0, broadcast)
    auto start = Clock::now();
    release_if_due();
    Eigen::VectorXd eta = mesh_eta_;
    if (structure_) eta = structure_->predict().head(structure_->modes());
    report.seconds_coupling += seconds_since(start);

    // 2. mesh: rigid motion composed with the elastic deformation of the predicted shape
    start = Clock::now();
    if (motion_) report.motion = move_mesh(t_next, eta);
    mesh_eta_previous_ = mesh_eta_;
    mesh_eta_ = eta;
    report.seconds_motion = seconds_since(start);

    // 3. flow: dual-time sub-iterations
    start = Clock::now();
    const double coupling_before = report.seconds_coupling;
    // The start phase's sub-iterations (time.start) for steps 1 .. start.steps: its own
    // solver, CFL, limits, drop and start, and no stop on Q.
    const bool starting = step_ < time_.start.steps;
    flow_.set_pseudo_time_solver(starting ? time_.start.pseudo_time_solver : pseudo_time_solver_);
    flow_.set_extrapolated_start(starting ? time_.start.extrapolate_start : extrapolate_start_);
    const double cfl = starting ? time_.start.cfl : time_.cfl;
    const int max_subiterations =
        starting ? time_.start.max_subiterations : time_.max_subiterations;
    const double target = std::pow(
        10.0, -(starting ? time_.start.subiteration_drop_orders : time_.subiteration_drop_orders));
    // (move_mesh left the geometry of the moved nodes: MeshMotion::place computes it.)
    report.residual_evaluations += flow_.begin_physical_step(dt_, motion_ != nullptr);
    Eigen::VectorXd previous; // Q of the last evaluated sub-iteration state
    bool stopped_on_forces = false;
    // The residual a stop on Q needs (none by default: relative residuals above 1 too).
    const double floor = settings_.force_stop_min_drop_orders > 0.0
                             ? std::pow(10.0, -settings_.force_stop_min_drop_orders)
                             : std::numeric_limits<double>::infinity();
    const double force_tolerance = starting ? 0.0 : settings_.force_tolerance;
    const StopTest forces_settled = [&](const ResidualReport& residual) {
        const auto begin = Clock::now();
        const Eigen::VectorXd Q = measure_generalized_forces();
        bool settled = false;
        if (previous.size() > 0) {
            report.force_change = relative_change(Q, previous);
            settled = force_tolerance > 0.0 && residual.relative <= floor &&
                      report.force_change <= force_tolerance;
        }
        previous = Q;
        report.seconds_coupling += seconds_since(begin);
        return stopped_on_forces = settled;
    };
    ResidualReport residual;
    int sub = 0;
    for (; sub <= max_subiterations; ++sub) {
        // After the last sub-iteration only the residual is measured.
        const bool last = sub == max_subiterations;
        residual = flow_.iterate(cfl, last ? 1e300 : target,
                                 modal_ && !last ? forces_settled : StopTest{});
        report.residual_evaluations += residual.residual_evaluations;
        report.linear_iterations += residual.linear_iterations;
        if (residual.converged) break;
        if (interrupt)
            if (std::string reason = interrupt(); !reason.empty()) throw StepInterrupted(reason);
    }
    flow_.end_physical_step();
    report.subiterations = std::min(sub, max_subiterations);
    report.residual_drop_orders = -std::log10(residual.relative);
    report.force_converged = stopped_on_forces;
    // (the last sub-iteration measures with no drop target: converged says nothing there)
    report.at_subiteration_limit =
        sub >= max_subiterations && !stopped_on_forces && !(residual.relative < target);
    report.seconds_flow = seconds_since(start) - (report.seconds_coupling - coupling_before);
    ++step_;

    // 4. generalized forces on the flow of t_(n+1); 5. structure: corrector
    start = Clock::now();
    if (structure_) {
        forces_ = measure_generalized_forces(); // the wall pressures of the final state
        if (!stopped_on_forces && previous.size() > 0)
            report.force_change = relative_change(forces_, previous);
        structure_->correct(forces_);
    }
    report.seconds_coupling += seconds_since(start);
    report.step = step_;
    return report;
}

ComponentStates AeroelasticStep::save() const {
    ComponentStates states;
    if (!structure_) return states;
    ComponentState motion;
    motion.put("eta", to_vector(mesh_eta_));
    motion.put("eta_previous", to_vector(mesh_eta_previous_));
    motion.put("generalized_forces", to_vector(forces_));
    states["motion"] = motion;
    states["structure"] = structure_->save();
    // The morphs are the same all run long; saved so that a restart need not select again.
    if (motion_ && motion_->modal_field_count() > 0)
        states["modal_morph"] = motion_->save_modal_morph();
    return states;
}

} // namespace spinflex
