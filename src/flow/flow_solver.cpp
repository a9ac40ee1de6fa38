#include "flow/flow_solver.hpp"

#include "core/collective_error.hpp"
#include "flow/ale_geometry.hpp"
#include "flow/step_start.hpp"
#include "mesh/quality.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace spinflex {

FlowSolver::FlowSolver(const Communicator& communicator, DistributedMesh& distributed,
                       FlowSettings settings)
    : communicator_(communicator), distributed_(distributed), settings_(std::move(settings)),
      flux_(numerical_flux(settings_.flux)) {
    const Mesh& mesh = distributed_.mesh;
    if (settings_.order != 1 && settings_.order != 2)
        throw CollectiveError("flow: order must be 1 or 2");
    std::string names;
    for (const std::string& marker : mesh.marker_names)
        names += (names.empty() ? "" : ", ") + marker;
    for (const auto& [entry, kind] : settings_.boundaries)
        if (std::none_of(mesh.marker_names.begin(), mesh.marker_names.end(),
                         [&](const std::string& m) { return marker_matches(m, entry); }))
            throw CollectiveError("flow: the boundary condition '" + name(kind) + "' for '" +
                                  entry + "' names no marker of the mesh (markers: " + names + ")");
    for (const std::string& marker : mesh.marker_names) {
        const auto it =
            std::find_if(settings_.boundaries.begin(), settings_.boundaries.end(),
                         [&](const auto& entry) { return marker_matches(marker, entry.first); });
        if (it == settings_.boundaries.end())
            throw CollectiveError("flow: no boundary condition for marker '" + marker +
                                  "' (give one in the 'boundaries' section)");
        marker_kind_.push_back(it->second);
    }
    const Primitive& inf = settings_.freestream;
    const double c = sound_speed(inf, settings_.gas);
    const double speed = norm(inf.velocity) + c;
    const double references[5] = {inf.density, speed, speed, speed, inf.pressure};
    std::copy(references, references + 5, reference_values_);
    state_.assign(std::size_t(mesh.cell_count()) * 5, 0.0);
    positions_ = mesh.nodes;
    face_grid_flux_.assign(mesh.face_count(), 0.0);
    swept_previous_.assign(mesh.face_count(), 0.0);
    volume_at_positions_ = volume_n_ = mesh.cell_volume;
    update_geometry_caches();
    set_uniform(inf);
    if (settings_.ilu_streamwise) set_streamwise_ilu_sequence();
}

void FlowSolver::update_geometry_caches() {
    if (stencil_.offsets.size() != std::size_t(distributed_.mesh.owned_cell_count) + 1)
        stencil_ = node_stencil(distributed_.mesh);
    compute_least_squares_coefficients(distributed_.mesh, stencil_);
    const Mesh& mesh = distributed_.mesh;
    venkatakrishnan_scales_ = settings_.limiter == Limiter::venkatakrishnan_wang
                                  ? std::vector<double>(std::size_t(mesh.owned_cell_count), 1.0)
                                  : venkatakrishnan_scales(mesh, settings_.venkatakrishnan_k);
    face_area_.resize(mesh.face_count());
    face_unit_normal_.resize(mesh.face_count());
    surface_current_ = false;
    for (Index f = 0; f < mesh.face_count(); ++f) {
        face_area_[f] = norm(mesh.face_area_vector[f]);
        face_unit_normal_[f] = mesh.face_area_vector[f] * (1.0 / face_area_[f]);
    }
}

void FlowSolver::set_uniform(const Primitive& q) {
    surface_current_ = false;
    const FlowVector u = conservative(q, settings_.gas);
    for (std::size_t c = 0; c < state_.size() / 5; ++c)
        for (int k = 0; k < 5; ++k)
            state_[5 * c + k] = u[k];
}

BoundaryKind FlowSolver::boundary_of(Index marker) const {
    return marker_kind_[marker];
}

double FlowSolver::grid_speed(Index f) const {
    const double w = face_grid_flux_[f];
    return w == 0.0 ? 0.0 : w / face_area_[f];
}

void FlowSolver::exchange_state() {
    distributed_.cell_halo.exchange(state_, 5);
}

void FlowSolver::compute_primitives() {
    const Index cells = distributed_.mesh.cell_count();
    primitives_.resize(std::size_t(cells) * 5);
    for (Index c = 0; c < cells; ++c) {
        const Primitive q = primitive(&state_[std::size_t(c) * 5], settings_.gas);
        double* p = &primitives_[std::size_t(c) * 5];
        p[0] = q.density, p[1] = q.velocity.x, p[2] = q.velocity.y, p[3] = q.velocity.z,
        p[4] = q.pressure;
    }
}

namespace {
void store(const Primitive& q, double* p) {
    p[0] = q.density, p[1] = q.velocity.x, p[2] = q.velocity.y, p[3] = q.velocity.z,
    p[4] = q.pressure;
}
} // namespace

void FlowSolver::compute_boundary_ghosts() {
    const Mesh& mesh = distributed_.mesh;
    ghosts_.resize(std::size_t(mesh.boundary_face_count()) * 5);
    for (Index f = mesh.interior_face_count; f < mesh.face_count(); ++f) {
        const Vec3& unit = face_unit_normal_[f];
        const Primitive inside = to_primitive(&primitives_[std::size_t(mesh.face_owner[f]) * 5]);
        const Primitive ghost =
            ghost_state(boundary_of(mesh.face_marker[f]), inside, settings_.freestream, unit,
                        grid_speed(f), settings_.gas);
        store(ghost, &ghosts_[std::size_t(f - mesh.interior_face_count) * 5]);
    }
}

// Wang's epsilon of each primitive variable: K (largest - least over all owned cells).
void FlowSolver::wang_epsilons(double* epsilon) const {
    const Mesh& mesh = distributed_.mesh;
    double extremes[10]; // -min[5], max[5]
    for (int k = 0; k < 5; ++k)
        extremes[k] = extremes[5 + k] = -std::numeric_limits<double>::infinity();
    for (Index c = 0; c < mesh.owned_cell_count; ++c)
        for (int k = 0; k < 5; ++k) {
            const double q = primitives_[std::size_t(c) * 5 + k];
            extremes[k] = std::max(extremes[k], -q);
            extremes[5 + k] = std::max(extremes[5 + k], q);
        }
    communicator_.max_in_place(std::span<double>(extremes, 10));
    for (int k = 0; k < 5; ++k)
        epsilon[k] = settings_.venkatakrishnan_k * std::max(extremes[5 + k] + extremes[k], 0.0);
}

void FlowSolver::compute_gradients() {
    const Mesh& mesh = distributed_.mesh;
    const bool limit = settings_.limiter != Limiter::none && !limiter_frozen_;
    least_squares_gradients(mesh, stencil_, primitives_, ghosts_, gradients_,
                            limit ? &bounds_ : nullptr);
    double wang_epsilon[5];
    if (limit && settings_.limiter == Limiter::venkatakrishnan_wang) wang_epsilons(wang_epsilon);
    limit_gradients(mesh, settings_.limiter, venkatakrishnan_scales_,
                    settings_.limiter == Limiter::venkatakrishnan_wang ? wang_epsilon
                                                                       : reference_values_,
                    primitives_, bounds_, gradients_, &frozen_limiter_, limiter_frozen_);
    if (limit && !step_limiter_.empty()) relax_limiter_toward_previous_step();
    distributed_.cell_halo.exchange(gradients_, 15);
}

// limiter_step_relaxation: the live factors (and the gradients they limited) become the
// relaxed ones. The relaxed factor is at most the live one, and 0 where that is, so the
// gradients scale by their ratio (no copy of the unlimited gradients).
void FlowSolver::relax_limiter_toward_previous_step() {
    const std::size_t owned = std::size_t(distributed_.mesh.owned_cell_count);
    for (std::size_t c = 0; c < owned; ++c)
        for (int k = 0; k < 5; ++k) {
            double& factor = frozen_limiter_[5 * c + k];
            if (!(factor > 0.0)) continue; // relaxed: 0 too
            const double relaxed = relaxed_limiter_factor(step_limiter_[5 * c + k], factor,
                                                          settings_.limiter_step_relaxation);
            const double scale = relaxed / factor;
            for (int i = 0; i < 3; ++i)
                gradients_[15 * c + 3 * k + i] *= scale;
            factor = relaxed;
        }
}

Primitive FlowSolver::reconstructed(Index cell, const Vec3& x) const {
    const double* q = &primitives_[std::size_t(cell) * 5];
    const double* g = &gradients_[std::size_t(cell) * 15];
    const Vec3 d = x - distributed_.mesh.cell_centroid[cell];
    double r[5];
    for (int k = 0; k < 5; ++k)
        r[k] = q[k] + g[3 * k] * d.x + g[3 * k + 1] * d.y + g[3 * k + 2] * d.z;
    // Keep positivity (and finite values): first order at this face otherwise.
    if (!(r[0] > 0.0) || !(r[4] > 0.0) || !std::isfinite(r[1] + r[2] + r[3]))
        return to_primitive(q);
    return to_primitive(r);
}

void FlowSolver::compute_residual() {
    const Mesh& mesh = distributed_.mesh;
    const Index owned = mesh.owned_cell_count;
    residual_.assign(std::size_t(owned) * 5, 0.0);
    const bool second = second_order_;
    auto reconstruct = [&](Index c, const Vec3& x) {
        return second ? reconstructed(c, x) : to_primitive(&primitives_[std::size_t(c) * 5]);
    };
    for (Index f = 0; f < mesh.interior_face_count; ++f) {
        const Index o = mesh.face_owner[f], n = mesh.face_neighbour[f];
        const double area = face_area_[f];
        const Vec3& unit = face_unit_normal_[f];
        const Vec3& x = mesh.face_centroid[f];
        const FlowVector F =
            flux_(reconstruct(o, x), reconstruct(n, x), unit, grid_speed(f), settings_.gas);
        double* ro = &residual_[std::size_t(o) * 5];
        for (int k = 0; k < 5; ++k)
            ro[k] += F[k] * area;
        if (n < owned) {
            double* rn = &residual_[std::size_t(n) * 5];
            for (int k = 0; k < 5; ++k)
                rn[k] -= F[k] * area;
        }
    }
    if (record_surface_) surface_pressure_.resize(mesh.boundary_face_count());
    for (Index f = mesh.interior_face_count; f < mesh.face_count(); ++f) {
        const Index o = mesh.face_owner[f];
        const double area = face_area_[f];
        const Vec3& unit = face_unit_normal_[f];
        const Primitive face = reconstruct(o, mesh.face_centroid[f]);
        if (record_surface_) surface_pressure_[f - mesh.interior_face_count] = face.pressure;
        const FlowVector F =
            boundary_flux(boundary_of(mesh.face_marker[f]), face, settings_.freestream, unit,
                          grid_speed(f), flux_, settings_.gas);
        double* ro = &residual_[std::size_t(o) * 5];
        for (int k = 0; k < 5; ++k)
            ro[k] += F[k] * area;
    }
    if (time_step_ > 0.0) {
        // Dual time: BDF1 on the first physical step, BDF2 after.
        const bool bdf2 = physical_step_ > 0;
        const double a = bdf2 ? 1.5 : 1.0, b = bdf2 ? 2.0 : 1.0, c = bdf2 ? 0.5 : 0.0;
        for (Index i = 0; i < owned; ++i)
            for (int k = 0; k < 5; ++k) {
                const std::size_t j = std::size_t(i) * 5 + k;
                double term = a * mesh.cell_volume[i] * state_[j] - b * volume_n_[i] * state_n_[j];
                if (bdf2) term += c * volume_nm1_[i] * state_nm1_[j];
                residual_[j] += term / time_step_;
            }
    }
}

void FlowSolver::compute_spectral_radii() {
    const Mesh& mesh = distributed_.mesh;
    face_lambda_.resize(mesh.face_count());
    const GasModel& gas = settings_.gas;
    for (Index f = 0; f < mesh.face_count(); ++f) {
        const Vec3& unit = face_unit_normal_[f];
        const double* a = &primitives_[std::size_t(mesh.face_owner[f]) * 5];
        const double* b = f < mesh.interior_face_count
                              ? &primitives_[std::size_t(mesh.face_neighbour[f]) * 5]
                              : &ghosts_[std::size_t(f - mesh.interior_face_count) * 5];
        double m[5];
        for (int k = 0; k < 5; ++k)
            m[k] = 0.5 * (a[k] + b[k]);
        const Primitive q = to_primitive(m);
        face_lambda_[f] = std::abs(dot(q.velocity, unit) - grid_speed(f)) + sound_speed(q, gas);
    }
}

double FlowSolver::density_residual_rms() const {
    const Mesh& mesh = distributed_.mesh;
    double sum = 0.0;
    for (Index i = 0; i < mesh.owned_cell_count; ++i) {
        const double r = residual_[std::size_t(i) * 5] / mesh.cell_volume[i];
        sum += r * r;
    }
    return std::sqrt(communicator_.sum(sum) / double(distributed_.global_cell_count));
}

ResidualReport FlowSolver::measure() {
    ResidualReport report;
    report.density_rms = density_residual_rms();
    if (reference_residual_ <= 0.0)
        reference_residual_ = report.density_rms > 0 ? report.density_rms : 1.0;
    if (first_residual_ <= 0.0) first_residual_ = reference_residual_;
    report.relative = report.density_rms / reference_residual_;
    report.second_order = second_order_;
    if (second_order_ && second_order_reference_ <= 0.0)
        second_order_reference_ = report.density_rms > 0 ? report.density_rms : 1.0;
    if (settings_.freeze_limiter_after_orders > 0 && !limiter_frozen_ && second_order_ &&
        report.density_rms / second_order_reference_ <
            std::pow(10.0, -settings_.freeze_limiter_after_orders))
        limiter_frozen_ = true;
    if (settings_.freeze_limiter_after_stall_iterations > 0 && !limiter_frozen_ && second_order_ &&
        time_step_ == 0.0) {
        constexpr double new_low = 0.9; // of the least so far: a fall, not a fluctuation
        if (second_order_least_ <= 0.0 || report.density_rms < new_low * second_order_least_)
            second_order_least_ = report.density_rms, stall_iterations_ = 0;
        else if (++stall_iterations_ >= settings_.freeze_limiter_after_stall_iterations)
            limiter_frozen_ = true;
    }
    return report;
}

// What every use of the state needs first: its halo cells, primitives and boundary ghosts.
void FlowSolver::derive_from_state() {
    exchange_state();
    compute_primitives();
    compute_boundary_ghosts();
}

// The residual of the current state: halo states, primitives, boundary states, limited
// gradients (frozen limiter if so set), spatial and unsteady terms.
void FlowSolver::spatial_residual(bool second_order) {
    derive_from_state();
    second_order_ = second_order;
    if (second_order_) compute_gradients();
    compute_residual();
}

// Everything an iteration needs before its update: the residual, the spectral radii and
// the residual norm.
ResidualReport FlowSolver::evaluate_residual(bool second_order) {
    record_surface_ = true;
    spatial_residual(second_order);
    record_surface_ = false;
    surface_current_ = true;
    compute_spectral_radii();
    return measure();
}

bool FlowSolver::stop_requested(ResidualReport& report, double stop_below,
                                const StopTest& stop_now) const {
    report.converged = report.relative < stop_below || (stop_now && stop_now(report));
    return report.converged;
}

const std::vector<double>& FlowSolver::surface_pressure() {
    if (!surface_current_) {
        record_surface_ = true;
        spatial_residual(second_order_now());
        record_surface_ = false;
        surface_current_ = true;
    }
    return surface_pressure_;
}

// Within a physical step the limiter keeps, after the first few sub-iterations, the
// values of the last of them: a limiter re-evaluated at every sub-iteration switches
// between cells and stalls the sub-iterations near one order, and Newton needs a
// differentiable residual. The price, on the Sod tube at 100 cells (a shock crossing
// 0.37 cells per step, the worst case): L1 density error 5.75e-3 with the limiter
// re-evaluated in every sub-iteration, 6.13e-3 frozen after the first, 5.86e-3 after
// the second (limiter_subiterations: 2).
void FlowSolver::freeze_limiter_for_step() {
    ++subiterations_in_step_;
    if (time_step_ > 0.0 && settings_.limiter_subiterations > 0 &&
        subiterations_in_step_ >= settings_.limiter_subiterations)
        limiter_frozen_ = true;
}

bool FlowSolver::second_order_now() const {
    return settings_.order == 2 && iterations_ >= settings_.first_order_iterations;
}

bool FlowSolver::newton_krylov_now() const {
    switch (settings_.pseudo_time_solver) {
    case PseudoTimeSolver::newton_krylov:
        return true;
    case PseudoTimeSolver::lu_sgs_then_newton_krylov:
        return limiter_frozen_;
    default:
        return false;
    }
}

ResidualReport FlowSolver::iterate(double cfl, double stop_below, const StopTest& stop_now) {
    if (newton_krylov_now()) return newton_krylov_iterate(cfl, stop_below, stop_now);
    ResidualReport report = evaluate_residual(second_order_now());
    if (stop_requested(report, stop_below, stop_now)) return report;
    surface_current_ = false;
    ++iterations_;
    freeze_limiter_for_step();
    compute_lusgs_diagonal(cfl);
    std::vector<double>& rhs = lusgs_rhs_;
    std::vector<double>& delta = lusgs_delta_;
    rhs.resize(residual_.size());
    for (std::size_t k = 0; k < rhs.size(); ++k)
        rhs[k] = -residual_[k];
    lusgs_solve(state_.data(), primitives_.data(), rhs, delta, true);
    for (std::size_t k = 0; k < delta.size(); ++k)
        state_[k] += delta[k];
    check_state();
    return report;
}

double FlowSolver::spectral_sum(Index cell) const {
    double sum = 0.0;
    for (Index f : distributed_.mesh.faces_of_cell(cell))
        sum += face_lambda_[f] * face_area_[f];
    return sum;
}

double FlowSolver::bdf_diagonal() const {
    if (!(time_step_ > 0.0)) return 0.0;
    return (physical_step_ > 0 ? 1.5 : 1.0) / time_step_; // BDF2, BDF1 on the first step
}

void FlowSolver::compute_lusgs_diagonal(double cfl) {
    const Mesh& mesh = distributed_.mesh;
    const Index owned = mesh.owned_cell_count;
    const double omega = settings_.lusgs_relaxation;
    const double unsteady_diagonal = bdf_diagonal();
    diagonal_.resize(owned);
    pseudo_time_term_.resize(owned);
    for (Index i = 0; i < owned; ++i) {
        const double sum = spectral_sum(i);
        // V / dtau = sum(lambda |S|) / CFL with the local pseudo-time step.
        const double local = cell_cfl_factor_.empty() ? cfl : cfl * cell_cfl_factor_[i];
        pseudo_time_term_[i] = sum / local;
        diagonal_[i] = sum / local + 0.5 * omega * sum + unsteady_diagonal * mesh.cell_volume[i];
    }
}

// Symmetric Gauss-Seidel solution of (D + L) D^-1 (D + U) delta = rhs, the off-diagonal
// blocks of neighbour j being 1/2 (A_j S_ij - omega lambda |S|) (Jameson & Yoon). The
// pseudo-time update (nonlinear) takes A_j du_j as the flux difference F(u_j + du_j) -
// F(u_j) and bounds each cell's correction: with the exact product A_j du_j instead, the
// missile's steady run fell into a two-step oscillation in one base-wake cell at 3.9
// orders on 2 ranks, while the flux difference converged. As a preconditioner (linear)
// it takes the exact product. Ghost cells are not swept (their corrections are lagged,
// i.e. zero). u and q: the conservative and primitive states of the linearisation.
void FlowSolver::lusgs_solve(const double* u, const double* q, const std::vector<double>& rhs,
                             std::vector<double>& delta, bool nonlinear, int sweeps) const {
    const Mesh& mesh = distributed_.mesh;
    const Index owned = mesh.owned_cell_count;
    const double omega = settings_.lusgs_relaxation;
    delta.assign(std::size_t(owned) * 5, 0.0);
    auto add_neighbour = [&](Index i, Index f, Index j, double* sum) {
        const double sign = mesh.face_owner[f] == i ? 1.0 : -1.0;
        const double area = face_area_[f];
        const Vec3 unit = face_unit_normal_[f] * sign;
        const double* du = &delta[std::size_t(j) * 5];
        const double* uj = u + std::size_t(j) * 5;
        const double speed = sign * grid_speed(f);
        FlowVector a;
        if (nonlinear) { // the flux difference F(u + du) - F(u)
            double perturbed[5];
            for (int k = 0; k < 5; ++k)
                perturbed[k] = uj[k] + du[k];
            const FlowVector f1 =
                physical_flux(primitive(perturbed, settings_.gas), unit, speed, settings_.gas);
            const FlowVector f0 =
                physical_flux(to_primitive(q + std::size_t(j) * 5), unit, speed, settings_.gas);
            for (int k = 0; k < 5; ++k)
                a[k] = f1[k] - f0[k];
        } else {
            a = physical_flux_jacobian_product(to_primitive(q + std::size_t(j) * 5), uj, du, unit,
                                               speed, settings_.gas);
        }
        const double dissipation = omega * face_lambda_[f];
        for (int k = 0; k < 5; ++k)
            sum[k] += 0.5 * area * (a[k] - dissipation * du[k]);
    };
    for (Index i = 0; i < owned; ++i) { // forward sweep (lower neighbours)
        double sum[5] = {};
        for (Index f : mesh.faces_of_cell(i)) {
            if (f >= mesh.interior_face_count) continue;
            const Index j = mesh.face_owner[f] == i ? mesh.face_neighbour[f] : mesh.face_owner[f];
            if (j < i) add_neighbour(i, f, j, sum);
        }
        double* d = &delta[std::size_t(i) * 5];
        for (int k = 0; k < 5; ++k)
            d[k] = (rhs[std::size_t(i) * 5 + k] - sum[k]) / diagonal_[i];
        if (nonlinear) limit_correction(u + std::size_t(i) * 5, d);
    }
    for (Index i = owned - 1; i >= 0; --i) { // backward sweep (upper neighbours, owned only)
        double sum[5] = {};
        for (Index f : mesh.faces_of_cell(i)) {
            if (f >= mesh.interior_face_count) continue;
            const Index j = mesh.face_owner[f] == i ? mesh.face_neighbour[f] : mesh.face_owner[f];
            if (j > i && j < owned) add_neighbour(i, f, j, sum);
        }
        double* d = &delta[std::size_t(i) * 5];
        for (int k = 0; k < 5; ++k)
            d[k] -= sum[k] / diagonal_[i];
        if (nonlinear) limit_correction(u + std::size_t(i) * 5, d);
    }
    // Further symmetric Gauss-Seidel sweeps on (D + L + U) delta = rhs (linear only).
    auto relax = [&](Index i) {
        double sum[5] = {};
        for (Index f : mesh.faces_of_cell(i)) {
            if (f >= mesh.interior_face_count) continue;
            const Index j = mesh.face_owner[f] == i ? mesh.face_neighbour[f] : mesh.face_owner[f];
            if (j < owned) add_neighbour(i, f, j, sum);
        }
        for (int k = 0; k < 5; ++k)
            delta[std::size_t(i) * 5 + k] = (rhs[std::size_t(i) * 5 + k] - sum[k]) / diagonal_[i];
    };
    for (int sweep = 1; sweep < sweeps && !nonlinear; ++sweep) {
        for (Index i = 0; i < owned; ++i)
            relax(i);
        for (Index i = owned - 1; i >= 0; --i)
            relax(i);
    }
}

// Scales a cell's correction so that density and pressure change by at most a factor 2
// either way, or rise by 1e-3 of the free stream's if that is more. Needed twice: the
// start from a uniform flow expands almost to vacuum behind the missile's blunt base,
// where a full step would overshoot to negative pressure; and inside the sweeps a large
// correction of one cell, passed through the flux differences of its neighbours, would
// grow from cell to cell. The additive rise is for a cell a transient emptied: doubling
// alone took a base-corner cell of the coarse missile (a scratch steady run with two
// nonlinear LU-SGS sweep pairs at CFL 40) back from 1e-33 Pa so slowly that the run
// stalled at 3.4 orders, and it stalled the medium missile's frozen problem at 2.07
// orders (6.2 orders with it). Near convergence the corrections are small and the limit
// does nothing (the missile's least converged pressure is 1.8e-2 of the free stream's).
double FlowSolver::limit_correction(const double* u, double* du) const {
    const Primitive old = primitive(u, settings_.gas);
    const Primitive& freestream = settings_.freestream;
    constexpr double rise_of_freestream = 1e-3;
    auto rise_bound = [&](double value, double freestream_value) {
        return std::max(2.0 * value, value + rise_of_freestream * freestream_value);
    };
    double factor = 1.0;
    for (int attempt = 0;; ++attempt, factor *= 0.5) {
        if (attempt == 60 || !std::isfinite(du[0] + du[1] + du[2] + du[3] + du[4])) {
            factor = 0.0;
            break;
        }
        double trial[5];
        for (int k = 0; k < 5; ++k)
            trial[k] = u[k] + factor * du[k];
        const Primitive q = primitive(trial, settings_.gas);
        if (q.density > 0.5 * old.density &&
            q.density < rise_bound(old.density, freestream.density) &&
            q.pressure > 0.5 * old.pressure &&
            q.pressure < rise_bound(old.pressure, freestream.pressure))
            break;
    }
    if (factor == 1.0) return factor;
    for (int k = 0; k < 5; ++k)
        du[k] = factor == 0.0 ? 0.0 : du[k] * factor; // (a NaN times 0 stays NaN)
    return factor;
}

ResidualReport FlowSolver::explicit_step(double cfl) {
    const Mesh& mesh = distributed_.mesh;
    const ResidualReport report = evaluate_residual(settings_.order == 2);
    surface_current_ = false;
    for (Index i = 0; i < mesh.owned_cell_count; ++i) {
        const double step = cfl / spectral_sum(i); // dtau / V
        for (int k = 0; k < 5; ++k)
            state_[std::size_t(i) * 5 + k] -= step * residual_[std::size_t(i) * 5 + k];
    }
    check_state();
    return report;
}

void FlowSolver::check_state() const {
    const Mesh& mesh = distributed_.mesh;
    // No Mach bound: an infinite one.
    const double max_mach_squared = settings_.max_mach > 0.0
                                        ? settings_.max_mach * settings_.max_mach
                                        : std::numeric_limits<double>::infinity();
    Index bad = -1;
    for (Index i = 0; i < mesh.owned_cell_count && bad < 0; ++i) {
        const Primitive q = primitive(&state_[std::size_t(i) * 5], settings_.gas);
        const double speed_squared = dot(q.velocity, q.velocity);
        // (negated comparisons: a NaN fails them)
        if (!(q.density > 0.0) || !(q.pressure > 0.0) || !std::isfinite(q.density + q.pressure) ||
            !(speed_squared * q.density <= max_mach_squared * settings_.gas.gamma * q.pressure))
            bad = i;
    }
    if (!communicator_.any(bad >= 0)) return;
    std::vector<double> mine;
    if (bad >= 0) {
        const Primitive q = primitive(&state_[std::size_t(bad) * 5], settings_.gas);
        const Vec3& x = mesh.cell_centroid[bad];
        const double mach = q.density > 0.0 && q.pressure > 0.0
                                ? norm(q.velocity) / sound_speed(q, settings_.gas)
                                : std::numeric_limits<double>::quiet_NaN();
        mine = {double(mesh.cell_global_ids.empty() ? bad : mesh.cell_global_ids[bad]),
                x.x,
                x.y,
                x.z,
                q.density,
                q.pressure,
                mach,
                norm(q.velocity)};
    }
    const auto all = communicator_.all_gather(mine);
    char bound[64] = "";
    if (settings_.max_mach > 0.0)
        std::snprintf(bound, sizeof bound, ", Mach below numerics.max_mach %.4g",
                      settings_.max_mach);
    char message[480];
    std::snprintf(message, sizeof message,
                  "the flow diverged: cell %lld at (%.4f, %.4f, %.4f) m has density %.4g kg/m^3, "
                  "pressure %.4g Pa, speed %.4g m/s, Mach %.4g (limits: positive%s; lower the "
                  "CFL number, start first order or with the Rusanov flux)",
                  (long long)all[0] + 1, all[1], all[2], all[3], all[4], all[5], all[7], all[6],
                  bound);
    throw FlowDivergence(message, GlobalIndex(all[0]), {all[1], all[2], all[3]});
}

int FlowSolver::begin_physical_step(double dt, bool geometry_of_the_nodes) {
    Mesh& mesh = distributed_.mesh;
    if (!(dt > 0.0)) throw Error("flow: physical time step must be positive");
    if (time_step_ > 0.0 && std::abs(dt - time_step_) > 1e-12 * dt)
        throw Error("flow: BDF2 needs a constant physical time step");
    if (settings_.quadratic_extrapolation) std::swap(state_nm2_, state_nm1_); // (reused)
    state_nm1_ = state_n_;
    state_n_ = state_;
    volume_nm1_ = volume_n_;
    volume_n_ = volume_at_positions_; // V^n: the geometry of the previous step's nodes
    bool moved = false;
    for (Index n = 0; n < mesh.node_count() && !moved; ++n)
        moved = mesh.nodes[n].x != positions_[n].x || mesh.nodes[n].y != positions_[n].y ||
                mesh.nodes[n].z != positions_[n].z;
    std::vector<double> swept(mesh.face_count(), 0.0);
    if (moved) {
        if (!geometry_of_the_nodes) compute_geometry(mesh); // the caller moved the nodes only
        swept = swept_volumes(mesh, positions_, mesh.nodes);
        positions_ = mesh.nodes;
        volume_at_positions_ = mesh.cell_volume;
        update_geometry_caches();
    }
    const bool bdf2 = physical_step_ > 0;
    for (Index f = 0; f < mesh.face_count(); ++f)
        face_grid_flux_[f] =
            bdf2 ? (3.0 * swept[f] - swept_previous_[f]) / (2.0 * dt) : swept[f] / dt;
    swept_previous_ = swept;
    time_step_ = dt;
    reference_residual_ = -1.0;
    surface_current_ = false;
    if (physical_step_ <= 1 || physical_step_ % settings_.preconditioner_refresh_steps == 0)
        block_jacobian_current_ = false;
    block_jacobian_inherited_ = block_jacobian_current_;
    if (cell_cfl_cut_in_step_) { // every cell back to the run's CFL number
        cell_cfl_factor_.clear();
        cell_cfl_cut_in_step_ = false;
        ++cell_cfl_version_;
    }
    newton_start_relative_ = -1.0;
    // The limiter of this step is set at its first sub-iteration (see FlowSettings),
    // relaxed from the previous step's factors if asked (none before the first step, nor
    // after a restart from a checkpoint without them: the live limiter then).
    if (settings_.limiter_subiterations > 0) limiter_frozen_ = false;
    const bool relax = settings_.limiter_step_relaxation < 1.0 && physical_step_ > 0 &&
                       frozen_limiter_.size() == std::size_t(mesh.owned_cell_count) * 5;
    if (relax)
        step_limiter_ = frozen_limiter_;
    else
        step_limiter_.clear();
    subiterations_in_step_ = 0;
    return settings_.extrapolate_start && physical_step_ > 0 ? start_from_extrapolation() : 0;
}

// The residual of U^n in the new step's equations becomes the reference, and its limiter
// counts as that of the step's first sub-iteration: the step's discrete equations stay
// those of a start from U^n (a limiter evaluated at the extrapolated state moved Q by
// 1e-3 on the spinning missile). Then the state moves to the extrapolation cell by cell
// (extrapolated_cell_state: quadratic once three levels exist, if asked, else linear,
// where that keeps density and pressure above half of U^n's).
int FlowSolver::start_from_extrapolation() {
    evaluate_residual(second_order_now());
    freeze_limiter_for_step();
    const std::size_t owned = std::size_t(distributed_.mesh.owned_cell_count);
    const bool quadratic = settings_.quadratic_extrapolation && physical_step_ >= 2 &&
                           state_nm2_.size() == state_n_.size();
    for (std::size_t i = 0; i < owned; ++i)
        extrapolated_cell_state(&state_n_[5 * i], &state_nm1_[5 * i],
                                quadratic ? &state_nm2_[5 * i] : nullptr, settings_.gas,
                                &state_[5 * i]);
    surface_current_ = false;
    return 1;
}

void FlowSolver::set_limiter(std::vector<double> factors, bool frozen) {
    factors.resize(std::size_t(distributed_.mesh.owned_cell_count) * 5, 1.0);
    frozen_limiter_ = std::move(factors);
    limiter_frozen_ = frozen;
    surface_current_ = false;
}

double FlowSolver::refreeze_limiter(double relaxation, double keep_below) {
    if (!limiter_frozen_) throw Error("refreeze_limiter needs a frozen limiter");
    const std::vector<double> frozen = frozen_limiter_;
    // The live limiter of the state (its factors written into frozen_limiter_): the
    // gradients alone, not the fluxes - the next evaluation computes the residual with the
    // factors this leaves (the full second-order residual computed here before was never
    // read: its fluxes were about 3 % of a frozen-phase iteration by the profile).
    limiter_frozen_ = false;
    derive_from_state();
    compute_gradients();
    limiter_frozen_ = true;
    surface_current_ = false;
    double change = 0.0;
    for (std::size_t k = 0; k < frozen.size(); ++k)
        change = std::max(change, std::abs(frozen_limiter_[k] - frozen[k]));
    change = communicator_.max(change);
    if (change < keep_below) {
        frozen_limiter_ = frozen;
        return change;
    }
    for (std::size_t k = 0; k < frozen.size(); ++k)
        frozen_limiter_[k] = frozen[k] + relaxation * (frozen_limiter_[k] - frozen[k]);
    return change;
}

void FlowSolver::restore_time_levels(double dt, long long step,
                                     const std::vector<Vec3>& previous_positions) {
    Mesh& mesh = distributed_.mesh;
    if (!(dt > 0.0) || step < 1) throw Error("flow: restore_time_levels needs dt > 0, step >= 1");
    // The volumes at the previous positions from the mesh itself, its nodes put back after:
    // a copy of the whole mesh instead was the largest allocation of a restart (0.5 KB per
    // cell).
    std::vector<Vec3> current = previous_positions;
    mesh.nodes.swap(current);
    compute_geometry(mesh);
    volume_n_ = mesh.cell_volume;
    mesh.nodes.swap(current);
    compute_geometry(mesh);
    volume_at_positions_ = mesh.cell_volume;
    swept_previous_ = swept_volumes(mesh, previous_positions, mesh.nodes);
    positions_ = mesh.nodes;
    update_geometry_caches();
    time_step_ = dt;
    physical_step_ = step;
    surface_current_ = false;
}

void FlowSolver::set_reference_geometry() {
    Mesh& mesh = distributed_.mesh;
    if (physical_step_ > 0 || time_step_ > 0.0)
        throw Error("flow: the reference geometry is set before the first physical step");
    compute_geometry(mesh);
    positions_ = mesh.nodes;
    volume_at_positions_ = volume_n_ = mesh.cell_volume;
    std::fill(face_grid_flux_.begin(), face_grid_flux_.end(), 0.0);
    std::fill(swept_previous_.begin(), swept_previous_.end(), 0.0);
    update_geometry_caches();
}

void FlowSolver::end_physical_step() {
    ++physical_step_;
}

double FlowSolver::dynamic_pressure() const {
    const Primitive& inf = settings_.freestream;
    return 0.5 * inf.density * dot(inf.velocity, inf.velocity);
}

ForceReport FlowSolver::forces(const std::string& marker, const Vec3& reference, Surface which) {
    const Mesh& mesh = distributed_.mesh;
    if (surface_pressure_.empty()) which = Surface::current; // nothing evaluated yet
    const std::vector<double>& pressure =
        which == Surface::current ? surface_pressure() : surface_pressure_;
    std::vector<double> sums(6, 0.0);
    const double p_inf = settings_.freestream.pressure;
    for (Index f = mesh.interior_face_count; f < mesh.face_count(); ++f) {
        if (!marker_matches(mesh.marker_names[mesh.face_marker[f]], marker)) continue;
        const double p = pressure[f - mesh.interior_face_count];
        const Vec3 force = mesh.face_area_vector[f] * (p - p_inf); // S points into the body
        const Vec3 moment = cross(mesh.face_centroid[f] - reference, force);
        sums[0] += force.x, sums[1] += force.y, sums[2] += force.z;
        sums[3] += moment.x, sums[4] += moment.y, sums[5] += moment.z;
    }
    communicator_.sum_in_place(sums);
    return {{sums[0], sums[1], sums[2]}, {sums[3], sums[4], sums[5]}};
}

std::vector<double> FlowSolver::pressure_coefficients() {
    const std::vector<double>& pressure = surface_pressure();
    const double q = dynamic_pressure(), p_inf = settings_.freestream.pressure;
    std::vector<double> cp(pressure.size());
    for (std::size_t b = 0; b < pressure.size(); ++b)
        cp[b] = (pressure[b] - p_inf) / q;
    return cp;
}

} // namespace spinflex
