// The block preconditioner of the Newton-Krylov pseudo-time solver: the exact Jacobian
// of the first-order residual with the run's numerical flux (Roe or AUSM+), each face's
// two 5x5 blocks by one-sided finite differences of the flux in the conservative
// variables of either cell (boundary faces: of the boundary flux in the interior state),
// plus the pseudo-time and BDF terms on the diagonal; solved approximately by symmetric
// block Gauss-Seidel sweeps over the owned cells (ghost corrections lagged, i.e. zero).
// Closer to the second-order residual's Jacobian than the scalar LU-SGS matrix, whose
// off-diagonal dissipation is the spectral radius (Rusanov) instead of the flux's own.
#include "flow/flow_solver.hpp"

#include <Eigen/Dense>

#include <cmath>

namespace spinflex {

namespace {
using Block = Block5;

FlowVector as_flow_vector(const double* u) {
    return {u[0], u[1], u[2], u[3], u[4]};
}

// target += sign * (block x) for a row-major 5 x 5 block of float or double entries.
template <class Entry>
void add_block_product(const Entry* block, double sign, const double* x, double* target) {
    for (int r = 0; r < 5; ++r) {
        double a = 0.0;
        for (int c = 0; c < 5; ++c)
            a += double(block[5 * r + c]) * x[c];
        target[r] += sign * a;
    }
}
} // namespace

void FlowSolver::build_block_jacobian() {
    const Mesh& mesh = distributed_.mesh;
    const Index owned = mesh.owned_cell_count;
    const GasModel& gas = settings_.gas;
    const double unsteady = bdf_diagonal();
    ++block_jacobian_builds_;
    face_blocks_.assign(std::size_t(mesh.interior_face_count) * 50, 0.0f);
    std::vector<Block5> diagonal(owned);
    for (Index i = 0; i < owned; ++i)
        diagonal[i] = Block::Identity() * (pseudo_time_term_[i] + unsteady * mesh.cell_volume[i]);
    // d flux / d u by forward differences; flux_of(u) is the face flux per unit area and
    // base its value at u.
    auto derivative = [&](const double* u, const FlowVector& base, auto&& flux_of, Block& block) {
        for (int k = 0; k < 5; ++k) {
            FlowVector moved = as_flow_vector(u);
            // Relative to the variable; a momentum may be near zero: then rho (|V| + c).
            const bool momentum = k >= 1 && k <= 3;
            const double size =
                momentum ? std::max(std::abs(u[k]), u[0] * reference_values_[1]) : std::abs(u[k]);
            const double h = 1e-7 * size;
            moved[k] += h;
            const FlowVector f = flux_of(moved);
            for (int r = 0; r < 5; ++r)
                block(r, k) = (f[r] - base[r]) / h;
        }
    };
    for (Index f = 0; f < mesh.face_count(); ++f) {
        const Index o = mesh.face_owner[f];
        const Vec3& n = face_unit_normal_[f];
        const double area = face_area_[f], speed = grid_speed(f);
        const double* uo = &state_[std::size_t(o) * 5];
        if (f >= mesh.interior_face_count) {
            if (o >= owned) continue;
            const BoundaryKind kind = boundary_of(mesh.face_marker[f]);
            auto flux_of = [&](const FlowVector& u) {
                return boundary_flux(kind, primitive(u, gas), settings_.freestream, n, speed, flux_,
                                     gas);
            };
            Block block;
            derivative(uo, flux_of(as_flow_vector(uo)), flux_of, block);
            diagonal[o] += block * area;
            continue;
        }
        const Index j = mesh.face_neighbour[f];
        const double* uj = &state_[std::size_t(j) * 5];
        const Primitive qo = primitive(uo, gas), qj = primitive(uj, gas);
        const FlowVector base = flux_(qo, qj, n, speed, gas); // one base flux for both sides
        Block left, right;
        derivative(
            uo, base,
            [&](const FlowVector& u) { return flux_(primitive(u, gas), qj, n, speed, gas); }, left);
        derivative(
            uj, base,
            [&](const FlowVector& u) { return flux_(qo, primitive(u, gas), n, speed, gas); },
            right);
        left *= area, right *= area;
        // R_o += F |S|, R_j -= F |S|: d R_o / d U_j = right, d R_j / d U_o = -left.
        float* store = &face_blocks_[std::size_t(f) * 50];
        for (int e = 0; e < 25; ++e)
            store[e] = float(left.data()[e]), store[25 + e] = float(right.data()[e]);
        diagonal[o] += left;
        if (j < owned) diagonal[j] -= right;
    }
    diagonal_inverse_.resize(std::size_t(owned) * 25);
    if (settings_.krylov_first_order_jacobian) {
        diagonal_fluxes_.resize(std::size_t(owned) * 25);
        for (Index i = 0; i < owned; ++i) {
            const Block fluxes = diagonal[i] - Block::Identity() * (pseudo_time_term_[i] +
                                                                    unsteady * mesh.cell_volume[i]);
            for (int e = 0; e < 25; ++e)
                diagonal_fluxes_[std::size_t(i) * 25 + e] = fluxes.data()[e];
        }
    }
    if (settings_.preconditioner == "block_ilu") {
        factor_block_ilu(diagonal);
        return;
    }
    for (Index i = 0; i < owned; ++i) {
        const Block inverse = diagonal[i].inverse();
        for (int e = 0; e < 25; ++e)
            diagonal_inverse_[std::size_t(i) * 25 + e] = inverse.data()[e];
    }
}

// Block ILU(0) on the face graph of the owned cells (in their reverse Cuthill-McKee
// order): row i holds L_ik (k < i) and U_ij (j > i) as float, U_ii^-1 as double.
void FlowSolver::factor_block_ilu(const std::vector<Block5>& diagonal) {
    const Mesh& mesh = distributed_.mesh;
    const Index owned = mesh.owned_cell_count;
    if (ilu_offsets_.size() != std::size_t(owned) + 1) { // the pattern: once per mesh
        ilu_offsets_.assign(1, 0);
        ilu_columns_.clear();
        ilu_faces_.clear();
        std::vector<std::pair<Index, Index>> row;
        for (Index i = 0; i < owned; ++i) {
            row.clear();
            for (Index f : mesh.faces_of_cell(i)) {
                if (f >= mesh.interior_face_count) continue;
                const Index j =
                    mesh.face_owner[f] == i ? mesh.face_neighbour[f] : mesh.face_owner[f];
                if (j < owned) row.push_back({j, f});
            }
            std::sort(row.begin(), row.end());
            for (const auto& [j, f] : row)
                ilu_columns_.push_back(j), ilu_faces_.push_back(f);
            ilu_offsets_.push_back(Index(ilu_columns_.size()));
        }
    }
    ilu_values_.resize(ilu_columns_.size() * 25);
    // Working copy of a row in double; A_ij from the face blocks.
    std::vector<Block> values;
    for (Index i = 0; i < owned; ++i) {
        const Index begin = ilu_offsets_[i], end = ilu_offsets_[i + 1];
        values.resize(std::size_t(end - begin));
        for (Index p = begin; p < end; ++p) {
            const Index f = ilu_faces_[p];
            const bool owner = mesh.face_owner[f] == i;
            const float* block = &face_blocks_[std::size_t(f) * 50 + (owner ? 25 : 0)];
            for (int e = 0; e < 25; ++e)
                values[p - begin].data()[e] = (owner ? 1.0 : -1.0) * double(block[e]);
        }
        Block pivot = diagonal[i];
        for (Index p = begin; p < end; ++p) {
            const Index k = ilu_columns_[p];
            if (k >= i) break;
            // L_ik = A_ik U_kk^-1; then A_ij -= L_ik U_kj for the j > k of row k in row i.
            const Eigen::Map<const Block> inverse_kk(&diagonal_inverse_[std::size_t(k) * 25]);
            values[p - begin] = values[p - begin] * inverse_kk;
            const Block& l = values[p - begin];
            for (Index q = ilu_offsets_[k]; q < ilu_offsets_[k + 1]; ++q) {
                const Index j = ilu_columns_[q];
                if (j <= k) continue;
                Block u;
                for (int e = 0; e < 25; ++e)
                    u.data()[e] = double(ilu_values_[std::size_t(q) * 25 + e]);
                if (j == i) {
                    pivot -= l * u;
                    continue;
                }
                for (Index r = begin; r < end; ++r)
                    if (ilu_columns_[r] == j) values[r - begin] -= l * u;
            }
        }
        const Block inverse = pivot.inverse();
        for (int e = 0; e < 25; ++e)
            diagonal_inverse_[std::size_t(i) * 25 + e] = inverse.data()[e];
        for (Index p = begin; p < end; ++p)
            for (int e = 0; e < 25; ++e)
                ilu_values_[std::size_t(p) * 25 + e] = float(values[p - begin].data()[e]);
    }
}

void FlowSolver::block_ilu_solve(const std::vector<double>& rhs, std::vector<double>& x) const {
    const Index owned = distributed_.mesh.owned_cell_count;
    x = rhs;
    auto subtract = [&](Index p, Index j, double* target) {
        add_block_product(&ilu_values_[std::size_t(p) * 25], -1.0, &x[std::size_t(j) * 5], target);
    };
    for (Index i = 0; i < owned; ++i) // L y = b (unit diagonal)
        for (Index p = ilu_offsets_[i]; p < ilu_offsets_[i + 1] && ilu_columns_[p] < i; ++p)
            subtract(p, ilu_columns_[p], &x[std::size_t(i) * 5]);
    for (Index i = owned - 1; i >= 0; --i) { // U x = y
        double* xi = &x[std::size_t(i) * 5];
        for (Index p = ilu_offsets_[i]; p < ilu_offsets_[i + 1]; ++p)
            if (ilu_columns_[p] > i) subtract(p, ilu_columns_[p], xi);
        const double* inverse = &diagonal_inverse_[std::size_t(i) * 25];
        double y[5];
        for (int r = 0; r < 5; ++r) {
            y[r] = 0.0;
            for (int c = 0; c < 5; ++c)
                y[r] += inverse[5 * r + c] * xi[c];
        }
        for (int r = 0; r < 5; ++r)
            xi[r] = y[r];
    }
}

// out = (V/dtau + 1.5 V/dt + dR1/dU) in over the owned cells, with the face blocks of the
// last build (ghost cells' entries exchanged) and the current pseudo-time and BDF terms.
void FlowSolver::first_order_jacobian_product(const std::vector<double>& in,
                                              std::vector<double>& out) {
    const Mesh& mesh = distributed_.mesh;
    const Index owned = mesh.owned_cell_count;
    const double unsteady = bdf_diagonal();
    product_input_.resize(std::size_t(mesh.cell_count()) * 5);
    std::copy(in.begin(), in.end(), product_input_.begin());
    distributed_.cell_halo.exchange(product_input_, 5);
    const std::vector<double>& x = product_input_;
    out.resize(std::size_t(owned) * 5);
    for (Index i = 0; i < owned; ++i) {
        double* target = &out[std::size_t(i) * 5];
        const double* xi = &x[std::size_t(i) * 5];
        const double scalar = pseudo_time_term_[i] + unsteady * mesh.cell_volume[i];
        for (int r = 0; r < 5; ++r)
            target[r] = scalar * xi[r];
        add_block_product(&diagonal_fluxes_[std::size_t(i) * 25], 1.0, xi, target);
    }
    for (Index f = 0; f < mesh.interior_face_count; ++f) {
        const Index o = mesh.face_owner[f], j = mesh.face_neighbour[f];
        const float* blocks = &face_blocks_[std::size_t(f) * 50];
        // Row o, column j: +right; row j, column o: -left (see build_block_jacobian).
        if (o < owned)
            add_block_product(blocks + 25, 1.0, &x[std::size_t(j) * 5], &out[std::size_t(o) * 5]);
        if (j < owned)
            add_block_product(blocks, -1.0, &x[std::size_t(o) * 5], &out[std::size_t(j) * 5]);
    }
}

void FlowSolver::block_sgs_solve(const std::vector<double>& rhs, std::vector<double>& x,
                                 int sweeps) const {
    const Mesh& mesh = distributed_.mesh;
    const Index owned = mesh.owned_cell_count;
    x.assign(std::size_t(owned) * 5, 0.0);
    auto relax = [&](Index i) {
        double sum[5];
        for (int k = 0; k < 5; ++k)
            sum[k] = rhs[std::size_t(i) * 5 + k];
        for (Index f : mesh.faces_of_cell(i)) {
            if (f >= mesh.interior_face_count) continue;
            const bool owner = mesh.face_owner[f] == i;
            const Index j = owner ? mesh.face_neighbour[f] : mesh.face_owner[f];
            if (j >= owned) continue;
            // Row i, column j: +right block if i owns the face, -left block otherwise.
            const float* block = &face_blocks_[std::size_t(f) * 50 + (owner ? 25 : 0)];
            add_block_product(block, owner ? -1.0 : 1.0, &x[std::size_t(j) * 5], sum);
        }
        const double* inverse = &diagonal_inverse_[std::size_t(i) * 25];
        for (int r = 0; r < 5; ++r) {
            double a = 0.0;
            for (int c = 0; c < 5; ++c)
                a += inverse[5 * r + c] * sum[c];
            x[std::size_t(i) * 5 + r] = a;
        }
    };
    for (int sweep = 0; sweep < sweeps; ++sweep) {
        for (Index i = 0; i < owned; ++i)
            relax(i);
        for (Index i = owned - 1; i >= 0; --i)
            relax(i);
    }
}

} // namespace spinflex
