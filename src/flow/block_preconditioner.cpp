// The block preconditioner of the Newton-Krylov pseudo-time solver: the exact Jacobian
// of the first-order residual with the run's numerical flux (Roe or AUSM+), each face's
// two 5x5 blocks by one-sided finite differences of the flux in the conservative
// variables of either cell (boundary faces: of the boundary flux in the interior state) -
// or, for Roe with frozen_dissipation_jacobian, analytically with |A| held fixed -
// plus the pseudo-time and BDF terms on the diagonal; solved approximately by symmetric
// block Gauss-Seidel sweeps over the owned cells (ghost corrections lagged, i.e. zero) or
// by its block ILU(0), or applied as the operator of a defect correction.
// Closer to the second-order residual's Jacobian than the scalar LU-SGS matrix, whose
// off-diagonal dissipation is the spectral radius (Rusanov) instead of the flux's own.
#include "flow/flow_solver.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>

namespace spinflex {

namespace {
using Block = Block5;

// Rows 0-3 of a 5-vector as one 4-wide vector (row 4 a scalar): GCC's generic vectors give
// packed arithmetic in any build (two SSE2 halves by default, one AVX2 register in the
// AVX2 clone), the same operations in the same order in every clone, so the same bits.
// Only references cross functions (a vector by value would change the ABI between clones).
using Vector4 = double __attribute__((vector_size(32)));
using FloatVector4 = float __attribute__((vector_size(16)));

// Every 5 x 5 block below (face blocks, diagonal blocks, ILU factors) is stored as float
// and column-major, entry (r, c) at 5 c + r, so that a product takes each column's rows
// 0-3 as one vector. Float: the blocks are a preconditioner's or a defect correction's
// approximate operator, and their products are bound by memory bandwidth.
[[gnu::always_inline]] inline void load_column(const float* column, Vector4& head) {
    FloatVector4 narrow;
    std::memcpy(&narrow, column, sizeof narrow);
    head = __builtin_convertvector(narrow, Vector4);
}

// (head, tail) -= B x, column by column. The sums stay in registers: summed into the
// target in memory, each store had to be read back before the next block's loads (the
// compiler cannot rule out that they alias), half of a block ILU solve's time.
[[gnu::always_inline]] inline void subtract_block_product(const float* block, const double* x,
                                                          Vector4& head, double& tail) {
    for (int c = 0; c < 5; ++c) {
        Vector4 column;
        load_column(block + 5 * c, column);
        head -= column * x[c];
        tail -= double(block[5 * c + 4]) * x[c];
    }
}

// target += sign * (B x).
void add_block_product(const float* block, double sign, const double* x, double* target) {
    Vector4 head{};
    double tail = 0.0;
    subtract_block_product(block, x, head, tail);
    for (int r = 0; r < 4; ++r)
        target[r] -= sign * head[r];
    target[4] -= sign * tail;
}

// The same 5 x 5 block as an Eigen matrix and back.
using StoredBlock = Eigen::Matrix<float, 5, 5, Eigen::ColMajor>;
Block5 stored_block(const float* block) {
    return Eigen::Map<const StoredBlock>(block).cast<double>();
}
void store_block(const Block5& value, float* block) {
    Eigen::Map<StoredBlock> stored(block);
    stored = value.cast<float>();
}

struct IluFactors {
    Index rows;
    const Index* offsets;          // row p's entries: [offsets[p], offsets[p + 1])
    const Index* columns;          // positions, ascending within a row
    const float* values;           // 25 per entry, column-major
    const float* diagonal_inverse; // 25 per row, column-major
};

// y := (LU)^-1 y in place, y in the factors' order: L z = y (unit diagonal), then U y = z,
// each row's sum in registers (see subtract_block_product).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))
#endif
void solve_block_ilu(const IluFactors& factors, double* y) {
    for (Index p = 0; p < factors.rows; ++p) {
        double* yp = y + std::size_t(p) * 5;
        Vector4 head;
        std::memcpy(&head, yp, sizeof head);
        double tail = yp[4];
        for (Index e = factors.offsets[p]; e < factors.offsets[p + 1] && factors.columns[e] < p;
             ++e)
            subtract_block_product(factors.values + std::size_t(e) * 25,
                                   y + std::size_t(factors.columns[e]) * 5, head, tail);
        std::memcpy(yp, &head, sizeof head);
        yp[4] = tail;
    }
    for (Index p = factors.rows - 1; p >= 0; --p) {
        double* yp = y + std::size_t(p) * 5;
        Vector4 head;
        std::memcpy(&head, yp, sizeof head);
        double tail = yp[4];
        for (Index e = factors.offsets[p + 1] - 1;
             e >= factors.offsets[p] && factors.columns[e] > p; --e)
            subtract_block_product(factors.values + std::size_t(e) * 25,
                                   y + std::size_t(factors.columns[e]) * 5, head, tail);
        const double z[5] = {head[0], head[1], head[2], head[3], tail};
        std::fill_n(yp, 5, 0.0);
        add_block_product(factors.diagonal_inverse + std::size_t(p) * 25, 1.0, z, yp);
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
    // d flux / d U by forward differences in the primitive variables, chained with the
    // exact d q / d U; flux_of(q) is the face flux per unit area and base its value at q.
    // Differences in U itself (as before) turned the pressure of a cell near vacuum
    // negative and its block NaN: at the missile's base corner p / (rho E) fell below
    // their 1e-7 step during a start, and the NaN filled the whole block ILU.
    const double velocity_step = 1e-7 * reference_values_[1]; // m/s: 1e-7 (|V| + c) free stream
    // d q / d U: rho' = rho'; u_i' = (m_i' - u_i rho') / rho;
    // p' = (gamma - 1) (|u|^2 / 2 rho' - u . m' + E').
    auto chain = [&](const Primitive& q, const FlowVector* by_primitive, Block& block) {
        const double g1 = gas.gamma - 1.0, inverse_density = 1.0 / q.density;
        const double u[3] = {q.velocity.x, q.velocity.y, q.velocity.z};
        const double half_speed_squared = 0.5 * dot(q.velocity, q.velocity);
        for (int r = 0; r < 5; ++r) {
            const double dp = by_primitive[4][r] * g1;
            double density_column = by_primitive[0][r] + dp * half_speed_squared;
            for (int i = 0; i < 3; ++i) {
                const double du = by_primitive[1 + i][r] * inverse_density;
                density_column -= du * u[i];
                block(r, 1 + i) = du - dp * u[i];
            }
            block(r, 0) = density_column;
            block(r, 4) = dp;
        }
    };
    auto derivative = [&](const Primitive& q, const FlowVector& base, auto&& flux_of,
                          Block& block) {
        FlowVector by_primitive[5]; // d F / d (rho, u, v, w, p)
        const double steps[5] = {1e-7 * q.density, velocity_step, velocity_step, velocity_step,
                                 1e-7 * q.pressure};
        for (int k = 0; k < 5; ++k) {
            Primitive moved = q;
            if (k == 0) moved.density += steps[0];
            if (k == 1) moved.velocity.x += steps[1];
            if (k == 2) moved.velocity.y += steps[2];
            if (k == 3) moved.velocity.z += steps[3];
            if (k == 4) moved.pressure += steps[4];
            const FlowVector f = flux_of(moved);
            for (int r = 0; r < 5; ++r)
                by_primitive[k][r] = (f[r] - base[r]) / steps[k];
        }
        chain(q, by_primitive, block);
    };
    // The blocks of the flux at the reconstructed face states (second order, if asked):
    // d F(U_L, U_R) / d U_L stands for d F / d U_o, the gradients' part left out.
    const bool face_states = settings_.preconditioner_face_states && second_order_;
    for (Index f = 0; f < mesh.face_count(); ++f) {
        const Index o = mesh.face_owner[f];
        const Vec3& n = face_unit_normal_[f];
        const double area = face_area_[f], speed = grid_speed(f);
        const double* uo = &state_[std::size_t(o) * 5];
        const Vec3& x = mesh.face_centroid[f];
        if (f >= mesh.interior_face_count) {
            if (o >= owned) continue;
            const Primitive inside = face_states ? reconstructed(o, x) : primitive(uo, gas);
            const BoundaryKind kind = boundary_of(mesh.face_marker[f]);
            auto flux_of = [&](const Primitive& q) {
                return boundary_flux(kind, q, settings_.freestream, n, speed, flux_, gas);
            };
            Block block;
            derivative(inside, flux_of(inside), flux_of, block);
            diagonal[o] += block * area;
            continue;
        }
        const Index j = mesh.face_neighbour[f];
        const Primitive qo = face_states ? reconstructed(o, x) : primitive(uo, gas);
        const Primitive qj =
            face_states ? reconstructed(j, x) : primitive(&state_[std::size_t(j) * 5], gas);
        Block left, right;
        if (settings_.frozen_dissipation_jacobian) {
            FlowVector by_left[5], by_right[5];
            roe_flux_primitive_derivatives(qo, qj, n, speed, gas, by_left, by_right);
            chain(qo, by_left, left);
            chain(qj, by_right, right);
        } else {
            const FlowVector base = flux_(qo, qj, n, speed, gas); // one base flux for both
            derivative(
                qo, base, [&](const Primitive& q) { return flux_(q, qj, n, speed, gas); }, left);
            derivative(
                qj, base, [&](const Primitive& q) { return flux_(qo, q, n, speed, gas); }, right);
        }
        left *= area, right *= area;
        // R_o += F |S|, R_j -= F |S|: d R_o / d U_j = right, d R_j / d U_o = -left.
        store_block(left, &face_blocks_[std::size_t(f) * 50]);
        store_block(right, &face_blocks_[std::size_t(f) * 50 + 25]);
        diagonal[o] += left;
        if (j < owned) diagonal[j] -= right;
    }
    diagonal_inverse_.resize(std::size_t(owned) * 25);
    if (settings_.krylov_first_order_jacobian) {
        diagonal_fluxes_.resize(std::size_t(owned) * 25);
        for (Index i = 0; i < owned; ++i) {
            const Block fluxes = diagonal[i] - Block::Identity() * (pseudo_time_term_[i] +
                                                                    unsteady * mesh.cell_volume[i]);
            store_block(fluxes, &diagonal_fluxes_[std::size_t(i) * 25]);
        }
    }
    if (settings_.preconditioner == "block_ilu") {
        factor_block_ilu(diagonal);
        return;
    }
    for (Index i = 0; i < owned; ++i)
        store_block(diagonal[i].inverse(), &diagonal_inverse_[std::size_t(i) * 25]);
}

// The streamwise order of the block ILU's elimination: the owned cells by the centroid's
// distance along the free stream (+x for a fluid at rest, core/constants.hpp), of the
// geometry the solver is made with (the undeformed mesh), so that a restart factors
// alike. In it a supersonic first-order upwind Jacobian is nearly block lower triangular
// (a face's flux depends on its upstream cell), and ILU(0) then nearly its exact LU.
// Without it the ILU keeps the cells' own order (the partition's reverse Cuthill-McKee).
void FlowSolver::set_streamwise_ilu_sequence() {
    const Mesh& mesh = distributed_.mesh;
    const Vec3& velocity = settings_.freestream.velocity;
    const double speed = norm(velocity);
    const Vec3 downstream = speed > 0.0 ? velocity * (1.0 / speed) : Vec3{1.0, 0.0, 0.0};
    std::vector<double> distance(mesh.owned_cell_count);
    for (Index i = 0; i < mesh.owned_cell_count; ++i)
        distance[i] = dot(mesh.cell_centroid[i], downstream);
    ilu_sequence_.resize(mesh.owned_cell_count);
    std::iota(ilu_sequence_.begin(), ilu_sequence_.end(), Index(0));
    std::stable_sort(ilu_sequence_.begin(), ilu_sequence_.end(),
                     [&](Index a, Index b) { return distance[a] < distance[b]; });
}

// Block ILU(0) on the face graph of the owned cells, stored and eliminated in the order
// of ilu_sequence_ (contiguous in memory, for the solve's sweeps): row p (the cell
// ilu_sequence_[p]) holds L_pk (k < p) and U_pj (j > p) as float, columns as positions,
// and diagonal_inverse_ U_pp^-1, also as float (column-major, as every block here).
void FlowSolver::factor_block_ilu(const std::vector<Block5>& diagonal) {
    const Mesh& mesh = distributed_.mesh;
    const Index owned = mesh.owned_cell_count;
    if (ilu_offsets_.size() != std::size_t(owned) + 1) { // the pattern: once per mesh
        if (ilu_sequence_.empty()) {                     // the cells' own order
            ilu_sequence_.resize(owned);
            std::iota(ilu_sequence_.begin(), ilu_sequence_.end(), Index(0));
        }
        std::vector<Index> position(owned); // of each cell in the sequence
        for (Index p = 0; p < owned; ++p)
            position[ilu_sequence_[p]] = p;
        ilu_offsets_.assign(1, 0);
        ilu_columns_.clear();
        ilu_faces_.clear();
        std::vector<std::pair<Index, Index>> row; // (position, face)
        for (Index i : ilu_sequence_) {
            row.clear();
            for (Index f : mesh.faces_of_cell(i)) {
                if (f >= mesh.interior_face_count) continue;
                const Index j =
                    mesh.face_owner[f] == i ? mesh.face_neighbour[f] : mesh.face_owner[f];
                if (j < owned) row.push_back({position[j], f});
            }
            std::sort(row.begin(), row.end());
            for (const auto& [position, f] : row)
                ilu_columns_.push_back(position), ilu_faces_.push_back(f);
            ilu_offsets_.push_back(Index(ilu_columns_.size()));
        }
    }
    ilu_values_.resize(ilu_columns_.size() * 25);
    // Working copy of a row in double; A_pj from the face blocks.
    std::vector<Block> values;
    for (Index p = 0; p < owned; ++p) {
        const Index i = ilu_sequence_[p];
        const Index begin = ilu_offsets_[p], end = ilu_offsets_[p + 1];
        values.resize(std::size_t(end - begin));
        for (Index e = begin; e < end; ++e) {
            const Index f = ilu_faces_[e];
            const bool owner = mesh.face_owner[f] == i;
            values[e - begin] = (owner ? 1.0 : -1.0) *
                                stored_block(&face_blocks_[std::size_t(f) * 50 + (owner ? 25 : 0)]);
        }
        Block pivot = diagonal[i];
        for (Index e = begin; e < end; ++e) {
            const Index k = ilu_columns_[e];
            if (k >= p) break;
            // L_pk = A_pk U_kk^-1; then A_pj -= L_pk U_kj for the j > k of row k in row p.
            values[e - begin] =
                values[e - begin] * stored_block(&diagonal_inverse_[std::size_t(k) * 25]);
            const Block& l = values[e - begin];
            for (Index q = ilu_offsets_[k]; q < ilu_offsets_[k + 1]; ++q) {
                const Index j = ilu_columns_[q];
                if (j <= k) continue;
                const Block u = stored_block(&ilu_values_[std::size_t(q) * 25]);
                if (j == p) {
                    pivot -= l * u;
                    continue;
                }
                for (Index r = begin; r < end; ++r)
                    if (ilu_columns_[r] == j) values[r - begin] -= l * u;
            }
        }
        store_block(pivot.inverse(), &diagonal_inverse_[std::size_t(p) * 25]);
        for (Index e = begin; e < end; ++e)
            store_block(values[e - begin], &ilu_values_[std::size_t(e) * 25]);
    }
}

void FlowSolver::block_ilu_solve(const std::vector<double>& rhs, std::vector<double>& x) {
    const Index owned = distributed_.mesh.owned_cell_count;
    std::vector<double>& y = ilu_work_; // in the factors' order
    y.resize(std::size_t(owned) * 5);
    for (Index p = 0; p < owned; ++p)
        std::copy_n(&rhs[std::size_t(ilu_sequence_[p]) * 5], 5, &y[std::size_t(p) * 5]);
    solve_block_ilu({owned, ilu_offsets_.data(), ilu_columns_.data(), ilu_values_.data(),
                     diagonal_inverse_.data()},
                    y.data());
    x.resize(std::size_t(owned) * 5);
    for (Index p = 0; p < owned; ++p)
        std::copy_n(&y[std::size_t(p) * 5], 5, &x[std::size_t(ilu_sequence_[p]) * 5]);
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
        double* xi = &x[std::size_t(i) * 5];
        std::fill_n(xi, 5, 0.0);
        add_block_product(&diagonal_inverse_[std::size_t(i) * 25], 1.0, sum, xi);
    };
    for (int sweep = 0; sweep < sweeps; ++sweep) {
        for (Index i = 0; i < owned; ++i)
            relax(i);
        for (Index i = owned - 1; i >= 0; --i)
            relax(i);
    }
}

} // namespace spinflex
