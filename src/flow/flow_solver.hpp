// Cell-centred finite-volume solver of the unsteady Euler equations in ALE form on a
// rank's part of a hybrid mesh: numerical flux by name (Roe, AUSM+, Rusanov), first- or
// second-order MUSCL (least-squares gradients, Venkatakrishnan or Barth-Jespersen
// limiter, optionally frozen), boundary conditions per marker, matrix-free LU-SGS
// (symmetric Gauss-Seidel with the spectral-radius diagonal, Jameson & Yoon) in pseudo
// time with local time steps, steady or dual time stepping with BDF2 in physical time
// (BDF1 on the first step), and the geometric conservation law on moving meshes.
//
// Parallel: the state and the limited gradients are exchanged before every residual;
// the LU-SGS sweeps run within each rank with the ghost corrections lagged (zero).
#pragma once

#include "core/error.hpp"
#include "flow/bc/boundary_condition.hpp"
#include "flow/flux/flux.hpp"
#include "flow/gradients.hpp"
#include "flow/linear/anderson.hpp"
#include "flow/linear/gmres.hpp"
#include "partition/distributed_mesh.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace spinflex {

// How each pseudo-time iteration solves its linear system: LU-SGS alone (one symmetric
// Gauss-Seidel sweep pair on the approximate first-order Jacobian), or a Newton step
// whose linear system with the exact second-order Jacobian (finite-difference
// products, limiter frozen within the step) is solved by GMRES preconditioned by LU-SGS
// - or LU-SGS while the limiter is live and Newton-Krylov once it is frozen (steady
// runs): the robust start through the transient and the limiter's settling, then
// Newton's convergence on a fixed discrete problem (the coarse missile: 3.2 -> 6.1
// orders in 13 Newton steps at an adaptive CFL up to 1000, where LU-SGS takes 240).
enum class PseudoTimeSolver { lu_sgs, newton_krylov, lu_sgs_then_newton_krylov };
PseudoTimeSolver pseudo_time_solver_from_name(const std::string& name);
std::string name(PseudoTimeSolver solver); // the config name

struct FlowSettings {
    GasModel gas;
    Primitive freestream;
    std::string flux = "roe";
    int order = 2;
    Limiter limiter = Limiter::venkatakrishnan;
    double venkatakrishnan_k = 5.0;
    // A cell faster than this Mach number (inertial velocity) is taken as a divergence: a
    // near-vacuum cell (Mach 2235 under a shock, seen with Newton-Krylov on a transonic wing)
    // is never reported as a result. <= 0: no Mach bound. read_flow_case sets 10 for a
    // subsonic free stream and none for a supersonic one (numerics.max_mach sets it): behind
    // a blunt base in supersonic flow the inviscid expansion is close to a vacuum, and the
    // missile started from a uniform M 2.5 flow goes there through cells of Mach 30-100
    // (p < 10 Pa) and of 35 000 K and 3 km/s (rho = 4e-4 kg/m^3) in its first iterations,
    // from which it recovers: no bound on Mach, speed or temperature holds there.
    double max_mach = 0.0;
    // Freeze the limiter once the residual has fallen this many orders from the first
    // second-order (limited) residual (<= 0: never): the factors frozen are always ones the
    // limiter computed, whatever the first-order phase reached.
    double freeze_limiter_after_orders = 0.0;
    // Steady: freeze it sooner, once this many iterations in a row brought the second-order
    // residual no new low (10 % below the least so far; <= 0: never): a live limiter at a
    // moving shock can hold the residual above any drop fixed in advance (the lambda-shock
    // wing's medium mesh: 1.8 orders, the freeze set at 1.5 never reached).
    int freeze_limiter_after_stall_iterations = 0;
    // Steady: once the frozen problem has converged, recompute the limiter from its
    // solution and move the frozen factors that fraction of the way to it (relaxation),
    // converge again, and so on until no factor would change by more than the tolerance
    // (<= 0: freeze once). The frozen factors then are the limiter of the converged state,
    // so the answer no longer depends on when (and on which partition's iterates) the
    // limiter froze. Relaxation 0.5 damps the two-state flip of chattering cells.
    double limiter_refreeze_tolerance = 0.0;
    double limiter_refreeze_relaxation = 0.5;
    // Steady, with the tolerance: refreeze (relaxed) after every iteration once frozen, not
    // only at converged states. The same fixed point and the same test at its end (a
    // converged state whose limiter moves no factor by the tolerance), reached while the
    // flow converges instead of converging it again after each move. The run applies it
    // (app/flow_run.cpp).
    bool limiter_refreeze_every_iteration = false;
    // Unsteady: the limiter is evaluated in the first this many sub-iterations of each
    // physical step, then kept for the rest of the step (<= 0: re-evaluated in every one).
    // With 1, the step's discrete equations depend on U^n only, so every pseudo-time
    // solver converges to the same U^(n+1).
    int limiter_subiterations = 1;
    // Unsteady: the sub-iterations of step n+1 start from U^n (false) or from the linear
    // extrapolation 2 U^n - U^(n-1) of the two last time levels (true; BDF1 first step and
    // cells where it would halve the density or pressure: U^n). The residual the
    // sub-iterations' drop is measured against stays that of U^n (one residual evaluation
    // more per step), so a good start is not asked for more orders than a plain one.
    bool extrapolate_start = false;
    // With extrapolate_start: the quadratic extrapolation 3 U^n - 3 U^(n-1) + U^(n-2) of
    // the three last time levels instead (subiteration_start: extrapolated_quadratic; the
    // linear one where only two exist, where a cell's levels jump or where the quadratic
    // would halve the density or pressure: extrapolated_cell_state). Its error is O(dt^3)
    // where the linear one's is O(dt^2): on the spinning missile the start's Q is within
    // 1e-4 of the step's answer, so that one Newton step ends most steps (docs/performance.md,
    // session 28) - where the limiter's history is smooth (limiter_step_relaxation); a
    // limiter that alternates between steps makes it worse.
    bool quadratic_extrapolation = false;
    // Unsteady: the limiter factors of each step relaxed toward the live limiter of U^n,
    // phi = min(phi_live, phi_live - (1 - r)(phi_live - phi_prev)) with phi_prev the previous
    // step's factors, r this (1: the live limiter, the default). The live limiter frozen at
    // U^n alternates between two values from one step to the next in cells that the
    // spinning missile's mesh carries through a shock (0.3 <-> 0.8 in about 160 cells at
    // the fins): each step's equations then change there, and that change is most of the
    // step's start residual. The relaxation damps the alternation (r = 1/2 removes it for a
    // gain of -1), as the steady refreeze's relaxation does; never above the live factor, so
    // the reconstruction stays within the bounds the live limiter keeps.
    double limiter_step_relaxation = 1.0;
    // Boundary condition of each marker: (marker name or prefix, condition).
    std::vector<std::pair<std::string, BoundaryKind>> boundaries;
    double lusgs_relaxation = 1.0; // omega >= 1 of the LU-SGS diagonal
    PseudoTimeSolver pseudo_time_solver = PseudoTimeSolver::lu_sgs;
    int krylov_iterations = 10;    // Newton-Krylov: GMRES iterations per Newton step at most
    int preconditioner_sweeps = 1; // symmetric Gauss-Seidel sweep pairs per preconditioning
    // Newton-Krylov preconditioner: "scalar" (sweeps of the LU-SGS matrix), "block_sgs"
    // (sweeps of the exact first-order Jacobian of the run's flux, 5x5 blocks) or
    // "block_ilu" (its block ILU(0) factors).
    std::string preconditioner = "scalar";
    // Unsteady, block preconditioners: the Jacobian and its factors are built at the first
    // Newton step of each physical step and serve its later Newton steps too (true), or
    // are rebuilt at every Newton step (false). Only the preconditioner is lagged: the
    // Newton residual and its products are those of the current state, so the converged
    // step is the same; a restart rebuilds at the same step as a straight run.
    bool preconditioner_per_physical_step = false;
    // With preconditioner_per_physical_step: kept across physical steps too, built at the
    // first Newton step of steps 0, 1, N, 2N, ... of the run (the BDF1 step 0 has its own
    // diagonal), and sooner once a Newton step with factors of an earlier step gained less
    // than half an order. A checkpoint every multiple of N steps then restarts bit for bit.
    int preconditioner_refresh_steps = 1;
    // Steady, block preconditioners: the Jacobian and its factors serve up to this many
    // Newton iterations in a row while the CFL number stays and the residual falls; rebuilt
    // at once after an iteration whose residual did not fall. With krylov_operator
    // first_order that Jacobian is also GMRES's operator: the iteration is then a defect
    // correction with a lagged first-order operator, whose fixed point is unchanged (the
    // residual is the current second-order one). 1: built at every Newton iteration.
    int preconditioner_refresh_iterations = 1;
    double krylov_tolerance = 0.05; // and the linear residual drop that ends them
    // Unsteady Newton-Krylov: a cell whose Newton correction the bound on its density and
    // pressure change had to shorten (limit_correction) has its pseudo-time CFL number
    // multiplied by this factor for the rest of the physical step (1: never), down to
    // bounded_cell_least_cfl. Where the linear model overshoots - near-vacuum cells at the
    // fins' trailing edges in the base plane of the medium missile - the shortened steps
    // spoil the neighbours' corrections and the Newton iterations stalled at 2.7 orders
    // with GMRES gaining nothing; a smaller local pseudo-time step keeps such a cell's
    // update inside the bound while the other cells keep the CFL number (the block
    // factors are rebuilt with the new diagonal). The least CFL number keeps a cell that
    // needs many bounded steps - one refilled from near vacuum - from crawling: at 30 the
    // medium missile's GMRES solves converged where at 1000 they stagnated, and such a
    // refill takes 22 Newton steps instead of 16 (60 and more without a floor).
    double bounded_cell_cfl_factor = 0.3;
    double bounded_cell_least_cfl = 30.0;
    // The operator GMRES solves with: the second-order residual's Jacobian by finite
    // differences of the residual (a Newton step, "matrix_free"), or the preconditioner's
    // assembled first-order Jacobian with the pseudo-time and BDF diagonal ("first_order":
    // an implicit defect-correction step, as SU2's implicit Euler; the residual stays the
    // second-order one, so the converged state is the same). With first_order a kept
    // preconditioner (preconditioner_refresh) lags the operator too: measured harmless on
    // the AGARD wing, not on the missile, whose second-order steps it does not converge.
    bool krylov_first_order_jacobian = false;
    // Block ILU: cells eliminated streamwise (true) or in the partition's order (false).
    bool ilu_streamwise = false;
    // Block preconditioners with the Roe flux: each face's blocks from Roe's flux with the
    // dissipation matrix |A| of the Roe average held fixed, analytically (true), or by
    // finite differences of the whole flux, 11 fluxes per face (false). Exact where the two
    // states agree; on the steady Roe wings 0.86-1.0 of the time (docs/performance.md,
    // session 26).
    bool frozen_dissipation_jacobian = false;
    // Steady, once the limiter is frozen: Anderson acceleration of the pseudo-time
    // iterations with this many differences kept (0: none). The run applies it
    // (app/flow_run.cpp); the fixed point is the same.
    int anderson_depth = 0;
    // Block preconditioners of second-order residuals: each face's flux Jacobian at the
    // reconstructed face states (true: closer to the second-order Jacobian, the gradients'
    // dependence left out) or at the two cells' states (false: the first-order Jacobian).
    bool preconditioner_face_states = false;
    // Pseudo-iterations run first order before second order starts (a robust start from
    // a uniform flow, e.g. behind the missile's blunt base).
    int first_order_iterations = 0;
};

struct ResidualReport {
    double density_rms = 0.0;     // RMS over all cells of (residual of rho) / volume, kg/(m^3 s)
    double relative = 1.0;        // density_rms over the first one of the run (or the step)
    int residual_evaluations = 1; // spent by the iteration (Newton-Krylov: 1 + GMRES iterations)
    // A Newton-Krylov iteration's linear solve: GMRES's iterations and its relative residual
    // |b - A M^-1 y| / |b| at the end (0 and 0 for an LU-SGS iteration or a stop before it).
    int linear_iterations = 0;
    double linear_residual = 0.0;
    bool converged = false;    // a stop criterion held: the state was left as it was
    bool second_order = false; // the residual is that of the second-order scheme
};

// Asked by iterate with the residual of the state it starts from (after the residual and
// the wall pressures of that state are formed; collective): true ends the iterations there.
using StopTest = std::function<bool(const ResidualReport& residual)>;

// A cell whose density or pressure became non-positive or not finite.
class FlowDivergence : public Error {
  public:
    FlowDivergence(const std::string& message, GlobalIndex cell, Vec3 location)
        : Error(message), cell_(cell), location_(location) {}
    GlobalIndex cell() const { return cell_; }
    Vec3 location() const { return location_; }

  private:
    GlobalIndex cell_;
    Vec3 location_;
};

// Where the residual is largest (see FlowSolver::largest_density_residual): the cell of
// largest |R_rho| / V and its state, for a log line that says where a stall sits.
struct ResidualPeak {
    double density_residual = 0.0; // |R_rho| / V, kg/(m^3 s)
    double density_rms = 0.0;      // the RMS of |R_rho| / V over all cells, kg/(m^3 s)
    GlobalIndex cell = -1;         // global cell index, 0-based
    Vec3 location;                 // its centroid, m, in the frame of the mesh nodes (inertial)
    double density = 0.0;          // kg/m^3
    double pressure = 0.0;         // Pa
    double mach = 0.0;             // |V| / c, the flow's velocity (not relative to the mesh)
};

struct ForceReport {
    Vec3 force_N, moment_Nm; // pressure (p - p_inf) force on the body and its moment
};

using Block5 = Eigen::Matrix<double, 5, 5, Eigen::RowMajor>;

class FlowSolver {
  public:
    FlowSolver(const Communicator& communicator, DistributedMesh& mesh, FlowSettings settings);

    void set_uniform(const Primitive& state);
    // 5 conservative values per local cell. The writable access marks the wall pressures
    // out of date (see surface_pressure); read through a const solver where possible.
    std::vector<double>& state() {
        surface_current_ = false;
        return state_;
    }
    const std::vector<double>& state() const { return state_; }
    const Mesh& mesh() const { return distributed_.mesh; }
    const FlowSettings& settings() const { return settings_; }
    // The pseudo-time solver of the next iterations (an unsteady run's start phase).
    void set_pseudo_time_solver(PseudoTimeSolver solver) { settings_.pseudo_time_solver = solver; }
    // Whether the next physical steps start from the extrapolation (FlowSettings).
    void set_extrapolated_start(bool extrapolate) { settings_.extrapolate_start = extrapolate; }

    // One pseudo-time iteration (steady, or a sub-iteration of the current physical
    // step): LU-SGS or a Newton-Krylov step. Returns the residual of the state it started
    // from; when that is already below stop_below (relative), or when stop_now (see
    // StopTest) returns true, the state is left as it is and the report says converged.
    // Collective.
    ResidualReport iterate(double cfl, double stop_below = 0.0, const StopTest& stop_now = {});
    // The next iteration is a Newton-Krylov step (else LU-SGS).
    bool newton_krylov_now() const;
    // One explicit forward-Euler step with local time steps (verification only).
    ResidualReport explicit_step(double cfl);

    // Physical time: starts step n+1 of size dt. If the mesh nodes moved since the last
    // step (by MeshMotion or a prescribed motion), the swept volumes and face grid fluxes
    // are formed here (BDF2 geometric conservation law). The mesh's geometry is recomputed
    // for the moved nodes unless the caller says it already is theirs (MeshMotion::place
    // computes it for its quality check). Returns the residual evaluations it spent (1 with
    // extrapolate_start after the first step, else 0).
    int begin_physical_step(double dt, bool geometry_of_the_nodes = false);
    void end_physical_step();
    bool unsteady() const { return time_step_ > 0.0; }
    long long physical_step() const { return physical_step_; }
    void reset_residual_reference() { reference_residual_ = -1.0; }
    // The residual that relative residuals are measured against (for restarts).
    double residual_reference() const { return reference_residual_; }
    void set_residual_reference(double value) { reference_residual_ = first_residual_ = value; }
    // The first second-order residual (RMS, kg/(m^3 s)): freeze_limiter_after_orders counts
    // from it. 0 before second order starts.
    double second_order_residual_reference() const { return second_order_reference_; }
    void set_second_order_residual_reference(double value) { second_order_reference_ = value; }
    // freeze_limiter_after_stall_iterations' count: the least second-order residual so far
    // (kg/(m^3 s); 0: none yet) and the iterations in a row without a new low since.
    std::pair<double, int> limiter_stall() const {
        return {second_order_least_, stall_iterations_};
    }
    void set_limiter_stall(double least, int iterations) {
        second_order_least_ = least, stall_iterations_ = iterations;
    }

    // The pressure of the scheme at every boundary face of the rank (index f -
    // interior_face_count), Pa: the reconstructed face state the boundary flux uses (on a
    // slip wall, the pressure of its momentum and energy fluxes), so that forces, Cp and
    // the structure's generalized forces see the pressure that does the flow's work on
    // the wall. Formed with every residual; when the state changed since the last one
    // (an update, a new geometry, a write through state()), formed anew here. Collective.
    const std::vector<double>& surface_pressure();
    // Which wall pressures: those of the current state (formed anew if needed), or those of
    // the state the last residual was evaluated on (no work; in a steady run the state
    // whose residual the iteration reports, one update behind).
    enum class Surface { current, last_evaluated };
    // Pressure force (p - p_inf) S and its moment about `reference` on the markers matching
    // `marker`, from the wall-face pressures, in the frame of the mesh nodes (inertial).
    // Collective.
    ForceReport forces(const std::string& marker, const Vec3& reference,
                       Surface which = Surface::current);
    // (p - p_inf) / q_inf at every boundary face of the rank, from surface_pressure.
    std::vector<double> pressure_coefficients();
    double dynamic_pressure() const;
    // Grid flux W_f of every face in the current step, m^3/s along the area vector.
    const std::vector<double>& face_grid_flux() const { return face_grid_flux_; }

    // Checks density, pressure (positive, finite) and the Mach number (below max_mach) of
    // the owned cells; throws FlowDivergence naming the first bad cell (collective).
    void check_state() const;
    // The cell of largest |R_rho| / V in the last evaluated residual (the one the last
    // iteration reported) and the state it was evaluated on. Ties go to the lowest global
    // index, so that every partition names the same cell. Collective.
    ResidualPeak largest_density_residual() const;
    // The last evaluated residual, 5 per owned cell (kg/s, N, W: not per volume).
    const std::vector<double>& residual() const { return residual_; }

    // Restarts: what a checkpoint needs beyond the state to continue a run bit for bit.
    long long iteration_count() const { return iterations_; }
    long long krylov_fallbacks() const { return krylov_fallbacks_; }
    // Newton steps after which cells had their CFL number cut (bounded_cell_cfl_factor).
    long long bounded_cell_cfl_cuts() const { return bounded_cell_cfl_cuts_; }
    long long block_jacobian_builds() const { return block_jacobian_builds_; }
    // Of these, the builds before their time: kept factors that had gone stale.
    long long stale_preconditioner_builds() const { return stale_preconditioner_builds_; }
    // Steady, preconditioner_refresh_iterations > 1: what a checkpoint keeps of the block
    // preconditioner for a restart to continue bit for bit - the state it was built at
    // (conservative, 5 per cell, owned cells first), its CFL number and the Newton
    // iterations it has served, and the last Newton iteration's relative residual (the
    // reuse test's); an empty state when no factors are kept.
    struct KeptPreconditioner {
        std::vector<double> state;
        double cfl = 0.0;
        int age = 0;
        double last_relative = -1.0;
    };
    KeptPreconditioner kept_preconditioner() const;
    // Builds the factors again from what a checkpoint kept (its state with the ghosts'
    // values too); the solver's state is left as it was. Collective.
    void restore_preconditioner(const KeptPreconditioner& kept);
    void set_iteration_count(long long count) { iterations_ = count; }
    // Ends a second-order run's first-order start now (settings.first_order_iterations):
    // the iteration count, which decides the order and is checkpointed, jumps to its end.
    void end_first_order_start() {
        iterations_ = std::max(iterations_, (long long)settings_.first_order_iterations);
    }
    bool limiter_frozen() const { return limiter_frozen_; }
    // 5 limiter factors per owned cell (empty before the first limited residual).
    const std::vector<double>& limiter_factors() const { return frozen_limiter_; }
    void set_limiter(std::vector<double> factors, bool frozen);
    // The limiter of the current state against the frozen factors (collective; needs a
    // frozen limiter): returns the largest change of any factor and, if it is at least
    // `keep_below`, moves the frozen factors `relaxation` of the way to the new ones
    // (else leaves them as they are: the converged state's problem).
    double refreeze_limiter(double relaxation, double keep_below);
    // Steady, settings.anderson_depth > 0 (flow/anderson_iteration.cpp): the state after
    // the last iteration replaced by Anderson's combination of it and the earlier
    // iterations. `started_from`: the state that iteration started from (owned cells
    // first); `limiter_started_from`: the limiter factors it started from when the limiter
    // moves with the iterations (then accelerated with the state; empty: the state alone).
    // An accelerated state that would halve a cell's density or pressure is refused (the
    // iteration's own is kept and the history forgotten): returns false then. Collective.
    bool accelerate(const std::vector<double>& started_from,
                    const std::vector<double>& limiter_started_from);
    void reset_acceleration() {
        if (anderson_) anderson_->reset();
    }
    // For checkpoints: the acceleration and its history (null: none); each of its vectors
    // holds per owned cell 5 values of the state, then 5 of the limiter (with_limiter).
    const AndersonAcceleration* acceleration() const { return anderson_.get(); }
    bool acceleration_with_limiter() const { return anderson_ && anderson_with_limiter_; }
    void restore_acceleration(AndersonHistory history, bool with_limiter);
    // Unsteady restart after `step` (>= 1) physical steps of dt: the mesh nodes are at
    // t_n, state() holds U^n and previous_state() U^(n-1); `previous_positions` are the
    // node positions at t_(n-1). Rebuilds V^n, V^(n-1) and the swept volumes of the last
    // step exactly as the run had them.
    void restore_time_levels(double dt, long long step,
                             const std::vector<Vec3>& previous_positions);

    // Takes the current node positions as the geometry at t_0, before the first physical
    // step (the mesh was moved to the structure's initial deformation: a state, not a
    // motion into the first step).
    void set_reference_geometry();

    // For checkpoints: previous time levels (unsteady).
    const std::vector<double>& limited_gradients() const { return gradients_; } // 15 per cell
    std::vector<double>& previous_state() { return state_n_; }
    std::vector<double>& older_state() { return state_nm1_; }
    // U^(n-2) within a step (quadratic_extrapolation; empty before it has one): what a
    // checkpoint of the state before the step holds as the oldest level.
    const std::vector<double>& oldest_state() const { return state_nm2_; }
    // The limiter factors of the step before the current one (limiter_step_relaxation < 1;
    // empty when the step took the live limiter): a checkpoint of the state before the step
    // holds these. After a step, limiter_factors() are that step's.
    const std::vector<double>& previous_step_limiter() const { return step_limiter_; }

  private:
    void update_geometry_caches();
    void exchange_state();
    void compute_primitives();
    void compute_boundary_ghosts();
    // The three above in order: what every use of state_ (a residual, the limiter, the
    // Jacobian) needs first.
    void derive_from_state();
    void compute_gradients();
    void relax_limiter_toward_previous_step();
    void wang_epsilons(double* epsilon) const;
    void compute_residual(); // residual_ of the owned cells (spatial + unsteady terms)
    // The second-order (limited) primitive state of a cell at the point x, or the cell's
    // own where that is not positive.
    Primitive reconstructed(Index cell, const Vec3& x) const;
    void compute_spectral_radii();
    void spatial_residual(bool second_order);
    bool second_order_now() const;
    // Steady with preconditioner_refresh_iterations > 1: factors may outlive their
    // iteration, so the state they were built at is kept for checkpoints.
    bool keeps_steady_factors() const {
        return time_step_ == 0.0 && settings_.preconditioner_refresh_iterations > 1;
    }
    double spectral_sum(Index cell) const; // sum over the cell's faces of lambda |S|, m^3/s
    double bdf_diagonal() const;           // 1.5 / dt (BDF2), 1 / dt (BDF1) or 0 (steady)
    void compute_lusgs_diagonal(double cfl);
    void lusgs_solve(const double* state, const double* primitives, const std::vector<double>& rhs,
                     std::vector<double>& delta, bool nonlinear, int sweeps = 1) const;
    void first_order_jacobian_product(const std::vector<double>& in, std::vector<double>& out);
    ResidualReport newton_krylov_iterate(double cfl, double stop_below, const StopTest& stop_now);
    void build_block_jacobian();
    void block_sgs_solve(const std::vector<double>& rhs, std::vector<double>& x, int sweeps) const;
    void set_streamwise_ilu_sequence();
    void factor_block_ilu(const std::vector<Block5>& diagonal);
    void block_ilu_solve(const std::vector<double>& rhs, std::vector<double>& x);
    void freeze_limiter_for_step();
    void make_acceleration(bool with_limiter);
    int start_from_extrapolation();
    BoundaryKind boundary_of(Index marker) const;
    double grid_speed(Index face) const;
    // RMS over all cells of (residual of rho) / volume of the last evaluated residual,
    // kg/(m^3 s) (collective).
    double density_residual_rms() const;
    ResidualReport measure();
    ResidualReport evaluate_residual(bool second_order);
    bool stop_requested(ResidualReport& report, double stop_below, const StopTest& stop_now) const;
    // Returns the factor the correction was scaled by (1: unchanged).
    double limit_correction(const double* state, double* correction) const;

    const Communicator& communicator_;
    DistributedMesh& distributed_;
    FlowSettings settings_;
    NumericalFlux flux_;
    std::vector<BoundaryKind> marker_kind_;
    double reference_values_[5];

    GradientStencil stencil_;
    std::vector<double> state_, primitives_, gradients_, ghosts_, residual_;
    std::vector<double> face_lambda_, frozen_limiter_;
    std::vector<double> face_area_, diagonal_, pseudo_time_term_, bounds_, venkatakrishnan_scales_;
    std::vector<Vec3> face_unit_normal_;
    std::vector<double> surface_pressure_; // per boundary face, of the last evaluated state
    bool surface_current_ = false;         // surface_pressure_ is that of state_
    bool record_surface_ = false;          // compute_residual records surface_pressure_
    // Block preconditioner, every 5 x 5 block float and column-major (block_preconditioner.cpp)
    std::vector<float> face_blocks_;      // 2 x 25 per interior face
    std::vector<float> diagonal_inverse_; // and 25 per owned cell
    std::vector<float> diagonal_fluxes_;  // krylov_first_order_jacobian: the diagonal's flux part
    std::vector<double> product_input_;   // its product's input with the ghost cells
    struct NewtonBuffers { // a Newton step's vectors, kept for the next (no page faults)
        std::vector<double> base_state, base_primitives, base_residual, weight, volume_scale, rhs,
            correction, b;
        GmresWorkspace krylov;
    } newton_buffers_;
    std::vector<double> lusgs_rhs_, lusgs_delta_; // an LU-SGS iteration's, kept likewise
    // settings.anderson_depth > 0: the acceleration, made at first use, and whether its
    // vectors hold the limiter factors too.
    std::unique_ptr<AndersonAcceleration> anderson_;
    bool anderson_with_limiter_ = false;
    std::vector<Index> ilu_offsets_, ilu_columns_, ilu_faces_; // block ILU(0) pattern
    std::vector<float> ilu_values_;                            // and its L, U blocks
    std::vector<Index> ilu_sequence_;       // the cells in the order of elimination
    std::vector<double> ilu_work_;          // the solve's vector, in that order
    bool block_jacobian_current_ = false;   // may serve this Newton step (see settings)
    bool block_jacobian_inherited_ = false; // built in an earlier physical step
    // Per owned cell, the factor of the pseudo-time CFL number in this physical step
    // (settings' bounded_cell_cfl_factor; empty: 1 everywhere). The version counts the
    // changes on every rank alike, so that the ranks agree on rebuilding the factors.
    std::vector<double> cell_cfl_factor_;
    bool cell_cfl_cut_in_step_ = false;
    long long cell_cfl_version_ = 0, block_jacobian_cfl_version_ = 0;
    int block_jacobian_age_ = 0;               // steady: Newton iterations the factors have served
    double block_jacobian_cfl_ = 0.0;          // steady: the CFL number they were built at
    std::vector<double> block_jacobian_state_; // steady, kept factors: the state of the build
    long long bounded_cell_cfl_cuts_ = 0;
    double newton_start_relative_ = -1.0; // this step's last Newton step's start residual
    bool limiter_frozen_ = false, second_order_ = false;
    long long iterations_ = 0;
    double reference_residual_ = -1.0, first_residual_ = -1.0;
    double second_order_reference_ = 0.0; // the first second-order residual of the run
    double second_order_least_ = 0.0;     // freeze_limiter_after_stall_iterations' count
    int stall_iterations_ = 0;

    // ALE / dual time
    std::vector<Vec3> positions_;             // node positions of the current geometry
    std::vector<double> face_grid_flux_;      // W_f, m^3/s along the area vector
    std::vector<double> swept_previous_;      // dV_f of the previous step
    std::vector<double> volume_at_positions_; // cell volumes of the geometry at positions_
    std::vector<double> volume_n_, volume_nm1_, state_n_, state_nm1_;
    std::vector<double> state_nm2_;    // quadratic_extrapolation only
    std::vector<double> step_limiter_; // the previous step's factors (relaxation)
    double time_step_ = 0.0;
    long long physical_step_ = 0;
    int subiterations_in_step_ = 0;
    long long krylov_fallbacks_ = 0;      // Newton-Krylov iterations that fell back to LU-SGS
    long long block_jacobian_builds_ = 0; // block preconditioners built (and factored)
    long long stale_preconditioner_builds_ = 0;
};

} // namespace spinflex
