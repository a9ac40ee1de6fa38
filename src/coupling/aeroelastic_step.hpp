// One physical step n -> n+1 (t_n -> t_n + dt) of an unsteady run: the loosely coupled
// CFD/CSD step of Li & Ye (2019).
//   1. structure: HLM predictor x^p_{n+1} = [eta^p; eta'^p] on rank 0, broadcast
//   2. mesh: every rank moves its part, rigid motion at t_{n+1} composed with the elastic
//      deformation d = sum_j eta^p_j D_j (body frame)
//   3. flow: dual-time sub-iterations of the BDF2 step (the case's pseudo-time solver),
//      stopped on the residual drop or, when asked, on the change of Q
//   4. Q_{n+1} on the wall faces from the flow's wall-face pressure, body frame, summed
//      over the ranks
//   5. structure: HLM corrector with Q_{n+1} (rank 0, Q~ = Q + 1/2 omega^T J_j omega
//      inside), broadcast of x_{n+1}, which starts the next predictor
// Without a structure the same step moves the mesh by the prescribed rigid motion only,
// or not at all (a fixed mesh): the prescribed-motion run is this step with the
// structure off. The flow solver stays unaware of the structure.
#pragma once

#include "coupling/aeroelastic_case.hpp"
#include "coupling/modal_interface.hpp"
#include "coupling/structure_participant.hpp"
#include "flow/flow_solver.hpp"
#include "io/component_state.hpp"
#include "motion/mesh_motion.hpp"

#include <Eigen/Dense>

#include <functional>
#include <string>

namespace spinflex {

struct StepReport {
    long long step = 0; // physical steps completed
    double time_s = 0.0;
    int subiterations = 0, residual_evaluations = 0;
    int linear_iterations = 0; // GMRES iterations of the step's Newton-Krylov sub-iterations
    double residual_drop_orders = 0.0;
    double force_change = 0.0;    // relative change of Q in the last sub-iteration (coupled)
    bool force_converged = false; // the sub-iterations stopped on it
    MotionReport motion;
    double seconds_motion = 0.0, seconds_flow = 0.0, seconds_coupling = 0.0;
    bool at_subiteration_limit = false; // ended on max_subiterations, no stop criterion met
};

// A step given up part-way (interrupt said so): the flow's previous time levels
// (flow.previous_state(), older_state()) and the components saved before the step still
// make the checkpoint of the steps completed.
class StepInterrupted : public Error {
  public:
    using Error::Error;
};

class AeroelasticStep {
  public:
    // The coupled parts may be null: no structure (prescribed motion), no mesh motion
    // (a fixed mesh). `modal` and `structure` go together.
    AeroelasticStep(const Communicator& communicator, FlowSolver& flow, const TimeSettings& time,
                    MeshMotion* motion, RigidMotion rigid, const ModalInterface* modal,
                    StructureParticipant* structure, AeroelasticSettings settings);

    // A new run at t = 0. The mesh deformed to eta(0) (a STATE, not a motion of the first
    // step) becomes the flow's geometry at t_0; the structure is released at the first step when
    // release_step is 0. Call after the flow state is loaded (Q(t_0) is measured here).
    // Collective. Returns the motion into the initial shape (its mesh quality).
    MotionReport start();
    // Continues after `step` steps: moves the mesh to t_(n-1) and t_n with the modal
    // displacements that moved it then (component "motion") and rebuilds the flow's time
    // levels (U^n in flow.state(), U^(n-1) in flow.previous_state() beforehand); restores
    // the structure (component "structure"). Collective. Returns the motion into the mesh of
    // t_n (its quality).
    MotionReport resume(long long step, const ComponentStates& components);
    StepReport advance(); // collective
    // Asked after every sub-iteration (collective; every rank must answer alike): a
    // non-empty answer ends the step with StepInterrupted(answer). Empty: never asked.
    std::function<std::string()> interrupt;

    long long step() const { return step_; }
    double time() const { return double(step_) * dt_; }
    bool coupled() const { return structure_ != nullptr; }
    const Eigen::VectorXd& generalized_forces() const { return forces_; } // Q at time()
    // The flow's generalized forces now (wall-face pressure, body frame). Collective.
    Eigen::VectorXd measure_generalized_forces();
    Eigen::Matrix3d body_to_inertial(double time_s) const;
    ComponentStates save() const; // "motion" and, coupled, "structure"

  private:
    MotionReport move_mesh(double time_s, const Eigen::VectorXd& eta);
    void release_if_due();

    const Communicator& communicator_;
    FlowSolver& flow_;
    TimeSettings time_;
    double dt_;
    MeshMotion* motion_;
    RigidMotion rigid_;
    const ModalInterface* modal_;
    StructureParticipant* structure_;
    AeroelasticSettings settings_;
    PseudoTimeSolver pseudo_time_solver_; // the case's, after time.start's steps
    bool extrapolate_start_;              // the case's subiteration_start, after them
    long long step_ = 0;
    double mesh_time_ = 0.0;                       // the time the mesh nodes are at
    Eigen::VectorXd forces_;                       // Q_n
    Eigen::VectorXd mesh_eta_, mesh_eta_previous_; // eta that moved the mesh at t_n, t_(n-1)
};

} // namespace spinflex
