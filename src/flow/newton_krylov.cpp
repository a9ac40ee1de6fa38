// Newton-Krylov pseudo-time iteration of FlowSolver: one Newton step on the pseudo-time
// regularised system (V/dtau + dR/dU) dU = -R, where R is the full second-order
// residual (with the unsteady BDF term). GMRES solves it matrix-free, each product
// (dR/dU) v being a finite difference of two residuals with the limiter frozen at the
// step's base state (so that R is differentiable), right-preconditioned by the LU-SGS
// sweeps or the block preconditioner; with krylov_operator first_order the products are
// those of the block preconditioner's assembled first-order Jacobian instead (a defect
// correction). Unknowns and equations are scaled by the free-stream values and the residual
// by 1/V, so that the GMRES norm is the RMS of the scaled time derivative, the norm the
// solver reports.
#include "flow/flow_solver.hpp"
#include "flow/linear/gmres.hpp"

#include <array>
#include <cmath>

namespace spinflex {

PseudoTimeSolver pseudo_time_solver_from_name(const std::string& name) {
    if (name == "lu_sgs") return PseudoTimeSolver::lu_sgs;
    if (name == "newton_krylov") return PseudoTimeSolver::newton_krylov;
    if (name == "lu_sgs_then_newton_krylov") return PseudoTimeSolver::lu_sgs_then_newton_krylov;
    throw Error("unknown pseudo-time solver '" + name +
                "' (valid: lu_sgs, newton_krylov, lu_sgs_then_newton_krylov)");
}

std::string name(PseudoTimeSolver solver) {
    switch (solver) {
    case PseudoTimeSolver::lu_sgs:
        return "lu_sgs";
    case PseudoTimeSolver::newton_krylov:
        return "newton_krylov";
    case PseudoTimeSolver::lu_sgs_then_newton_krylov:
        return "lu_sgs_then_newton_krylov";
    }
    return "?";
}

ResidualReport FlowSolver::newton_krylov_iterate(double cfl, double stop_below,
                                                 const StopTest& stop_now) {
    const Mesh& mesh = distributed_.mesh;
    const std::size_t owned = std::size_t(mesh.owned_cell_count);
    const bool second = second_order_now();
    ResidualReport report = evaluate_residual(second); // the limiter of the base state
    if (stop_requested(report, stop_below, stop_now)) return report;
    surface_current_ = false;
    ++iterations_;
    compute_lusgs_diagonal(cfl);

    // The step's vectors live in newton_buffers_: assigned, not allocated, at every Newton
    // step (fresh allocations cost page faults: a third of a coupled missile step).
    NewtonBuffers& buffers = newton_buffers_;
    buffers.base_state = state_;
    buffers.base_primitives = primitives_;
    buffers.base_residual = residual_;
    const std::vector<double>& base_state = buffers.base_state;
    const std::vector<double>& base_primitives = buffers.base_primitives;
    const std::vector<double>& base_residual = buffers.base_residual;
    const FlowVector scale = conservative_scales(settings_.freestream, settings_.gas);
    // weight = 1 / (V s_k) scales the equations; volume_scale = V s_k undoes it. The loops
    // of a product multiply (no division, no e % 5): 0.42 instead of 0.81 ms per product
    // on a rank of the coarse missile.
    std::vector<double>& weight = buffers.weight;
    std::vector<double>& volume_scale = buffers.volume_scale;
    weight.resize(owned * 5), volume_scale.resize(owned * 5);
    for (std::size_t i = 0; i < owned; ++i)
        for (int k = 0; k < 5; ++k) {
            volume_scale[5 * i + k] = mesh.cell_volume[i] * scale[k];
            weight[5 * i + k] = 1.0 / volume_scale[5 * i + k];
        }
    std::array<double, 5> inverse_scale;
    for (int k = 0; k < 5; ++k)
        inverse_scale[k] = 1.0 / scale[k];
    const InnerProduct inner = [&](const std::vector<double>& a, const std::vector<double>& b) {
        double sum = 0.0;
        for (std::size_t e = 0; e < a.size(); ++e)
            sum += a[e] * b[e];
        return communicator_.sum(sum);
    };
    auto scaled_norm = [&](const double* v) {
        double sum = 0.0;
        for (std::size_t i = 0; i < owned; ++i)
            for (int k = 0; k < 5; ++k) {
                const double scaled = v[5 * i + k] * inverse_scale[k];
                sum += scaled * scaled;
            }
        return std::sqrt(communicator_.sum(sum));
    };
    const double state_norm = scaled_norm(base_state.data());
    const bool block = settings_.preconditioner != "scalar";
    // Factors kept from an earlier physical step are rebuilt once a Newton step with them
    // gained less than half an order: on the medium missile, factors 2-5 steps old took
    // 9-16 Newton steps where fresh ones took 6.
    const bool stale = block_jacobian_inherited_ && newton_start_relative_ > 0.0 &&
                       report.relative > std::pow(10.0, -0.5) * newton_start_relative_;
    const bool unsteady_reuse = settings_.preconditioner_per_physical_step && time_step_ > 0.0 &&
                                block_jacobian_current_ && !stale &&
                                block_jacobian_cfl_version_ == cell_cfl_version_;
    // Steady (preconditioner_refresh_iterations): the factors of an earlier iteration while
    // they serve well - the CFL number unchanged and the residual fallen since the last
    // Newton iteration. A lagged Jacobian costs nothing in accuracy, only in convergence,
    // and its build and factors were half of a first-order-operator iteration on the
    // coarse missile (docs/performance.md, session 23).
    const bool steady_reuse = time_step_ == 0.0 && block_jacobian_current_ &&
                              block_jacobian_age_ < settings_.preconditioner_refresh_iterations &&
                              cfl == block_jacobian_cfl_ &&
                              report.relative < newton_start_relative_ &&
                              block_jacobian_cfl_version_ == cell_cfl_version_;
    if (block && !(unsteady_reuse || steady_reuse)) {
        build_block_jacobian();
        block_jacobian_cfl_version_ = cell_cfl_version_;
        block_jacobian_cfl_ = cfl;
        block_jacobian_age_ = 0;
        if (keeps_steady_factors())
            block_jacobian_state_ = state_; // for a checkpoint (kept_preconditioner)
        stale_preconditioner_builds_ += stale;
        block_jacobian_inherited_ = false;
    }
    ++block_jacobian_age_;
    block_jacobian_current_ = block;
    newton_start_relative_ = report.relative;
    std::vector<double>& rhs = buffers.rhs;
    rhs.resize(owned * 5);
    auto precondition = [&](const std::vector<double>& in, std::vector<double>& correction) {
        for (std::size_t e = 0; e < in.size(); ++e)
            rhs[e] = in[e] * volume_scale[e];
        if (settings_.preconditioner == "block_ilu")
            block_ilu_solve(rhs, correction);
        else if (block)
            block_sgs_solve(rhs, correction, settings_.preconditioner_sweeps);
        else
            lusgs_solve(base_state.data(), base_primitives.data(), rhs, correction, false,
                        settings_.preconditioner_sweeps);
    };

    const bool frozen_before = limiter_frozen_;
    limiter_frozen_ = true; // R stays differentiable along the products
    std::vector<double>& correction = buffers.correction;
    const LinearOperator apply = [&](const std::vector<double>& in, std::vector<double>& out) {
        precondition(in, correction);
        if (settings_.krylov_first_order_jacobian) {
            first_order_jacobian_product(correction, out);
            for (std::size_t e = 0; e < out.size(); ++e)
                out[e] *= weight[e];
            return;
        }
        const double size = scaled_norm(correction.data());
        out.resize(in.size()); // every entry is written below (no zero fill per product)
        if (size == 0.0) {
            std::fill(out.begin(), out.end(), 0.0);
            return;
        }
        // The usual sqrt(machine epsilon) step, but no entry may change by more than 1e-5
        // of its own value (a cell near vacuum behind the base would turn negative).
        double largest_ratio = 0.0;
        for (std::size_t i = 0; i < owned; ++i)
            for (const std::size_t e : {5 * i, 5 * i + 4}) // density and energy
                largest_ratio = std::max(largest_ratio, std::abs(correction[e] / base_state[e]));
        largest_ratio = communicator_.max(largest_ratio);
        double epsilon = 1e-7 * (1.0 + state_norm) / size;
        if (largest_ratio > 0.0) epsilon = std::min(epsilon, 1e-5 / largest_ratio);
        for (std::size_t e = 0; e < owned * 5; ++e)
            state_[e] = base_state[e] + epsilon * correction[e];
        spatial_residual(second);
        const double inverse_epsilon = 1.0 / epsilon;
        for (std::size_t i = 0; i < owned; ++i)
            for (std::size_t e = 5 * i; e < 5 * i + 5; ++e)
                out[e] = weight[e] * ((residual_[e] - base_residual[e]) * inverse_epsilon +
                                      pseudo_time_term_[i] * correction[e]);
    };
    std::vector<double>& b = buffers.b;
    b.resize(owned * 5);
    for (std::size_t e = 0; e < b.size(); ++e)
        b[e] = -weight[e] * base_residual[e];
    const GmresResult linear = gmres(
        apply, inner, b, {settings_.krylov_iterations, settings_.krylov_tolerance}, buffers.krylov);
    limiter_frozen_ = frozen_before;
    freeze_limiter_for_step();

    precondition(linear.solution, correction);
    bool finite = true;
    for (double v : correction)
        finite = finite && std::isfinite(v);
    if (communicator_.any(!finite)) {
        // A Krylov step that is not finite (a product through an unphysical state):
        // this iteration falls back to the bounded LU-SGS update.
        for (std::size_t e = 0; e < rhs.size(); ++e)
            rhs[e] = -base_residual[e];
        lusgs_solve(base_state.data(), base_primitives.data(), rhs, correction, true);
        ++krylov_fallbacks_;
    }
    state_ = base_state;
    const double least_factor = std::min(1.0, settings_.bounded_cell_least_cfl / cfl);
    const bool cut_bounded_cells =
        time_step_ > 0.0 && settings_.bounded_cell_cfl_factor < 1.0 && least_factor < 1.0;
    bool cut = false;
    for (std::size_t i = 0; i < owned; ++i) {
        if (limit_correction(&state_[5 * i], &correction[5 * i]) < 1.0 && cut_bounded_cells) {
            if (cell_cfl_factor_.empty()) cell_cfl_factor_.assign(owned, 1.0);
            cell_cfl_factor_[i] =
                std::max(cell_cfl_factor_[i] * settings_.bounded_cell_cfl_factor, least_factor);
            cut = true;
        }
        for (int k = 0; k < 5; ++k)
            state_[5 * i + k] += correction[5 * i + k];
    }
    if (cut_bounded_cells && communicator_.any(cut)) {
        cell_cfl_cut_in_step_ = true;
        ++cell_cfl_version_;
        ++bounded_cell_cfl_cuts_;
    }
    residual_ = base_residual;
    primitives_ = base_primitives;
    check_state();
    report.residual_evaluations =
        1 + (settings_.krylov_first_order_jacobian ? 0 : linear.iterations);
    report.linear_iterations = linear.iterations;
    report.linear_residual = linear.relative_residual;
    return report;
}

FlowSolver::KeptPreconditioner FlowSolver::kept_preconditioner() const {
    KeptPreconditioner kept;
    if (!keeps_steady_factors() || !block_jacobian_current_ || block_jacobian_state_.empty())
        return kept;
    kept.state = block_jacobian_state_;
    kept.cfl = block_jacobian_cfl_;
    kept.age = block_jacobian_age_;
    kept.last_relative = newton_start_relative_;
    return kept;
}

// The build of newton_krylov_iterate from the same inputs: the state's primitives, boundary
// ghosts and spectral radii, the pseudo-time term of the CFL number, then the Jacobian of
// the cells' states (kept factors are refused at face states, which would need the
// gradients and limiter of that moment too).
void FlowSolver::restore_preconditioner(const KeptPreconditioner& kept) {
    if (kept.state.empty() || settings_.preconditioner == "scalar") return;
    std::vector<double> current = state_;
    state_ = kept.state;
    derive_from_state();
    compute_spectral_radii();
    compute_lusgs_diagonal(kept.cfl);
    build_block_jacobian();
    block_jacobian_state_ = kept.state;
    block_jacobian_current_ = true;
    block_jacobian_cfl_ = kept.cfl;
    block_jacobian_cfl_version_ = cell_cfl_version_;
    block_jacobian_age_ = kept.age;
    newton_start_relative_ = kept.last_relative;
    state_ = std::move(current);
    derive_from_state(); // the state's own again
    surface_current_ = false;
}

} // namespace spinflex
