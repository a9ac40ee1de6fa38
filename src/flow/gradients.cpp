#include "flow/gradients.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

namespace spinflex {

Limiter limiter_from_name(const std::string& name) {
    if (name == "venkatakrishnan") return Limiter::venkatakrishnan;
    if (name == "venkatakrishnan_wang") return Limiter::venkatakrishnan_wang;
    if (name == "barth_jespersen") return Limiter::barth_jespersen;
    if (name == "none") return Limiter::none;
    throw Error("unknown limiter '" + name +
                "' (valid: venkatakrishnan, venkatakrishnan_wang, barth_jespersen, none)");
}

// The members (about 70 per cell) are written into space reserved once for the most there
// can be (each node's cells counted at every node of the cell: about 1.4 times the
// members; untouched, the excess costs address space only). Grown by insertion instead,
// the copies and page faults of the reallocations were a fifth of the fine missile's
// solver set-up. A cell's members are found once each by stamping them with the cell, and
// kept in ascending order.
GradientStencil node_stencil(const Mesh& mesh) {
    const Index owned = mesh.owned_cell_count;
    std::size_t most = 0;
    for (Index c = 0; c < owned; ++c) {
        most += mesh.faces_of_cell(c).size();
        for (Index node : mesh.nodes_of_cell(c))
            most += std::size_t(mesh.node_cell_offsets[node + 1] - mesh.node_cell_offsets[node]);
    }
    GradientStencil stencil;
    stencil.members.reserve(most);
    stencil.offsets.reserve(std::size_t(owned) + 1);
    std::vector<Index> stamp(std::size_t(mesh.cell_count()), -1);
    for (Index c = 0; c < owned; ++c) {
        const std::size_t first = stencil.members.size();
        for (Index node : mesh.nodes_of_cell(c))
            for (Index k = mesh.node_cell_offsets[node]; k < mesh.node_cell_offsets[node + 1];
                 ++k) {
                const Index m = mesh.node_cells[k];
                if (m != c && stamp[m] != c) stamp[m] = c, stencil.members.push_back(m);
            }
        std::sort(stencil.members.begin() + std::ptrdiff_t(first), stencil.members.end());
        for (Index f : mesh.faces_of_cell(c))
            if (mesh.face_neighbour[f] < 0)
                stencil.members.push_back(-1 - (f - mesh.interior_face_count));
        stencil.offsets.push_back(Index(stencil.members.size()));
    }
    return stencil;
}

namespace {
Vec3 member_offset(const Mesh& mesh, Index c, Index member) {
    const Vec3& x = member >= 0 ? mesh.cell_centroid[member]
                                : mesh.face_centroid[mesh.interior_face_count - 1 - member];
    return x - mesh.cell_centroid[c];
}

// rho, u, v, w of a cell as one 4-wide vector (p is handled as a scalar): GCC's generic
// vectors give packed arithmetic in any build (two SSE2 halves by default, one AVX2
// register in the AVX2 clones below) with the additions in the same order as scalar code,
// so every clone gives the same bits. The least-squares coefficients use the same type
// for four stencil members at a time.
// (No function takes one by value or returns one: that would change the ABI between the
// clones; lane_sum below takes a reference and is inlined into each clone.)
using Vector4 = double __attribute__((vector_size(32)));

[[gnu::always_inline]] inline double lane_sum(const Vector4& v) {
    return (v[0] + v[1]) + (v[2] + v[3]);
}
} // namespace

// Four members at a time: their weighted offsets w d (kept for the second pass) and the six
// distinct entries of M = sum w d d^T in 4-wide vectors, the symmetric 3 x 3 inverse by
// cofactors, then c = M^-1 w d. In scalar form with Eigen's general 3 x 3 matrices this was
// 6 ns per member (the gradient pass from the same coefficients takes 2), and it runs at
// every step of a moving mesh. Only a degenerate cell's coefficients are zeroed: zeroing
// the whole array (12 bytes per member) cost a fifth of the pass.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))
#endif
void compute_least_squares_coefficients(const Mesh& mesh, GradientStencil& stencil) {
    stencil.coefficients.resize(stencil.members.size() * 3);
    std::vector<double> weighted; // w d of one cell's members: x, y, z in blocks of four
    for (Index c = 0; c < mesh.owned_cell_count; ++c) {
        const Index first = stencil.offsets[c], count = stencil.offsets[c + 1] - first;
        const Index padded = (count + 3) / 4 * 4;
        weighted.resize(std::size_t(padded) * 3);
        Vector4 xx{}, xy{}, xz{}, yy{}, yz{}, zz{};
        for (Index k = 0; k < padded; k += 4) {
            Vector4 dx{}, dy{}, dz{}, member{};
            for (Index lane = 0; lane < 4 && k + lane < count; ++lane) {
                const Vec3 d = member_offset(mesh, c, stencil.members[first + k + lane]);
                dx[lane] = d.x, dy[lane] = d.y, dz[lane] = d.z, member[lane] = 1.0;
            }
            // 1 / |d|^2 for the members, 0 for the padding lanes (0 / 1).
            const Vector4 w = member / (dx * dx + dy * dy + dz * dz + (1.0 - member));
            const Vector4 ex = w * dx, ey = w * dy, ez = w * dz;
            std::memcpy(&weighted[std::size_t(k) * 3], &ex, sizeof ex);
            std::memcpy(&weighted[std::size_t(k) * 3 + 4], &ey, sizeof ey);
            std::memcpy(&weighted[std::size_t(k) * 3 + 8], &ez, sizeof ez);
            xx += ex * dx, xy += ex * dy, xz += ex * dz;
            yy += ey * dy, yz += ey * dz, zz += ez * dz;
        }
        const double a = lane_sum(xx), b = lane_sum(xy), e = lane_sum(xz), d = lane_sum(yy),
                     f = lane_sum(yz), g = lane_sum(zz);
        // Cofactors of the symmetric [a b e; b d f; e f g].
        const double ca = d * g - f * f, cb = e * f - b * g, ce = b * f - e * d;
        const double cd = a * g - e * e, cf = b * e - a * f, cg = a * d - b * b;
        const double determinant = a * ca + b * cb + e * ce;
        const double trace = (a + d + g) / 3.0;
        float* out = &stencil.coefficients[std::size_t(first) * 3];
        // A degenerate stencil (all members in a plane) gets a zero gradient: first order there.
        const bool invertible = std::abs(determinant) > 1e-12 * trace * trace * trace;
        const double inverse = 1.0 / determinant;
        const double ia = ca * inverse, ib = cb * inverse, ie = ce * inverse, id = cd * inverse,
                     i_f = cf * inverse, ig = cg * inverse;
        if (!invertible || !std::isfinite(ia + ib + ie + id + i_f + ig)) {
            std::fill(out, out + std::size_t(count) * 3, 0.0f);
            continue;
        }
        for (Index k = 0; k < padded; k += 4) {
            Vector4 ex, ey, ez;
            std::memcpy(&ex, &weighted[std::size_t(k) * 3], sizeof ex);
            std::memcpy(&ey, &weighted[std::size_t(k) * 3 + 4], sizeof ey);
            std::memcpy(&ez, &weighted[std::size_t(k) * 3 + 8], sizeof ez);
            const Vector4 cx = ia * ex + ib * ey + ie * ez;
            const Vector4 cy = ib * ex + id * ey + i_f * ez;
            const Vector4 cz = ie * ex + i_f * ey + ig * ez;
            for (Index lane = 0; lane < 4 && k + lane < count; ++lane) {
                float* member = &out[3 * std::size_t(k + lane)];
                member[0] = float(cx[lane]), member[1] = float(cy[lane]),
                member[2] = float(cz[lane]);
            }
        }
    }
}

std::vector<double> venkatakrishnan_scales(const Mesh& mesh, double K) {
    std::vector<double> scales(mesh.owned_cell_count);
    for (Index c = 0; c < mesh.owned_cell_count; ++c)
        scales[c] = K * K * K * mesh.cell_volume[c]; // (K h)^3 with h^3 = V
    return scales;
}

namespace {
// The stencil pass: gradients (and, when WithBounds, the bounds) of the owned cells.
template <bool WithBounds>
[[gnu::always_inline]] inline void stencil_pass(const Mesh& mesh, const GradientStencil& stencil,
                                                const double* q, const double* ghosts,
                                                double* gradients, double* bounds) {
    const float* coefficients = stencil.coefficients.data();
    for (Index c = 0; c < mesh.owned_cell_count; ++c) {
        const double* qc = &q[std::size_t(c) * 5];
        Vector4 centre;
        std::memcpy(&centre, qc, sizeof centre);
        const double centre_p = qc[4];
        Vector4 gx{}, gy{}, gz{}, low = centre, high = centre;
        double px = 0.0, py = 0.0, pz = 0.0, low_p = centre_p, high_p = centre_p;
        for (Index m = stencil.offsets[c]; m < stencil.offsets[c + 1]; ++m) {
            const Index member = stencil.members[m];
            const double* qn =
                member >= 0 ? &q[std::size_t(member) * 5] : &ghosts[std::size_t(-1 - member) * 5];
            const double cx = coefficients[3 * m], cy = coefficients[3 * m + 1],
                         cz = coefficients[3 * m + 2];
            Vector4 value;
            std::memcpy(&value, qn, sizeof value);
            const Vector4 dq = value - centre;
            const double dp = qn[4] - centre_p;
            gx += cx * dq, gy += cy * dq, gz += cz * dq;
            px += cx * dp, py += cy * dp, pz += cz * dp;
            if constexpr (WithBounds) {
                low = value < low ? value : low, high = high < value ? value : high;
                low_p = std::min(low_p, qn[4]), high_p = std::max(high_p, qn[4]);
            }
        }
        double* out = &gradients[std::size_t(c) * 15];
        for (int k = 0; k < 4; ++k)
            out[3 * k] = gx[k], out[3 * k + 1] = gy[k], out[3 * k + 2] = gz[k];
        out[12] = px, out[13] = py, out[14] = pz;
        if constexpr (WithBounds) {
            double* b = &bounds[std::size_t(c) * 10];
            std::memcpy(b, &low, sizeof low), b[4] = low_p;
            std::memcpy(b + 5, &high, sizeof high), b[9] = high_p;
        }
    }
}
} // namespace

// (x86-64: an AVX2 clone chosen at run time where the CPU has it; the default clone runs
// everywhere.)
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))
#endif
void least_squares_gradients(const Mesh& mesh, const GradientStencil& stencil,
                             const std::vector<double>& q, const std::vector<double>& ghosts,
                             std::vector<double>& gradients, std::vector<double>* bounds) {
    // Only the owned cells are written here; the halo exchange fills the others.
    gradients.resize(std::size_t(mesh.cell_count()) * 15);
    if (bounds) {
        bounds->resize(std::size_t(mesh.owned_cell_count) * 10);
        stencil_pass<true>(mesh, stencil, q.data(), ghosts.data(), gradients.data(),
                           bounds->data());
    } else {
        stencil_pass<false>(mesh, stencil, q.data(), ghosts.data(), gradients.data(), nullptr);
    }
}

namespace {
// Venkatakrishnan's factor of the owned cells, the first four variables (rho, u, v, w) as
// one Vector4 and p as a scalar: per face, d2 = g . (x_f - x_c) the unlimited change and d1
// the room to the stencil's bound on that side; phi = ((d1^2 + eps^2) d2 + 2 d2^2 d1) /
// ((d1^2 + 2 d2^2 + d1 d2 + eps^2) d2), the least over the faces (none where d2 = 0, 0
// where phi is not finite). Lane by lane the operations of the scalar formula in its
// order, so every clone gives the scalar code's bits; without branches on the data (the
// sign of d2 is a coin toss from face to face: the branchy loop cost as much as a gradient
// pass).
[[gnu::always_inline]] inline void
venkatakrishnan_pass(const Mesh& mesh, const std::vector<double>& scales, const double* reference,
                     const double* q, const double* bounds, double* gradients, double* frozen) {
    Vector4 reference4;
    std::memcpy(&reference4, reference, sizeof reference4);
    const Vector4 zero{}, one = zero + 1.0;
    for (Index c = 0; c < mesh.owned_cell_count; ++c) {
        double* g = &gradients[std::size_t(c) * 15];
        const double* qc = &q[std::size_t(c) * 5];
        const double* low = &bounds[std::size_t(c) * 10];
        const double* high = low + 5;
        Vector4 centre, least, largest;
        std::memcpy(&centre, qc, sizeof centre);
        std::memcpy(&least, low, sizeof least);
        std::memcpy(&largest, high, sizeof largest);
        const Vector4 gx{g[0], g[3], g[6], g[9]}, gy{g[1], g[4], g[7], g[10]},
            gz{g[2], g[5], g[8], g[11]};
        const Vector4 epsilon2 = scales[c] * reference4 * reference4;
        const double epsilon2_p = scales[c] * reference[4] * reference[4];
        Vector4 factor = one;
        double factor_p = 1.0;
        for (Index f : mesh.faces_of_cell(c)) {
            const Vec3 d = mesh.face_centroid[f] - mesh.cell_centroid[c];
            const Vector4 d2 = gx * d.x + gy * d.y + gz * d.z;
            const Vector4 d1 = d2 > zero ? largest - centre : least - centre;
            const Vector4 num = (d1 * d1 + epsilon2) * d2 + 2.0 * d2 * d2 * d1;
            const Vector4 den = d1 * d1 + 2.0 * d2 * d2 + d1 * d2 + epsilon2;
            Vector4 phi = num / (den * d2);
            phi = d2 == zero ? one : phi; // nothing to limit on this face
            const Vector4 clamped = phi < zero ? zero : phi;
            const Vector4 lower = clamped < factor ? clamped : factor;
            factor = phi - phi == zero ? lower : zero; // phi - phi is 0 only when phi is finite
            const double d2_p = g[12] * d.x + g[13] * d.y + g[14] * d.z;
            if (d2_p == 0.0) continue;
            const double d1_p = d2_p > 0.0 ? high[4] - qc[4] : low[4] - qc[4];
            const double num_p = (d1_p * d1_p + epsilon2_p) * d2_p + 2.0 * d2_p * d2_p * d1_p;
            const double den_p = d1_p * d1_p + 2.0 * d2_p * d2_p + d1_p * d2_p + epsilon2_p;
            const double phi_p = num_p / (den_p * d2_p);
            factor_p = std::isfinite(phi_p) ? std::min(factor_p, std::max(phi_p, 0.0)) : 0.0;
        }
        for (int k = 0; k < 4; ++k)
            for (int i = 0; i < 3; ++i)
                g[3 * k + i] *= factor[k];
        for (int i = 0; i < 3; ++i)
            g[12 + i] *= factor_p;
        if (frozen) {
            for (int k = 0; k < 4; ++k)
                frozen[std::size_t(c) * 5 + k] = factor[k];
            frozen[std::size_t(c) * 5 + 4] = factor_p;
        }
    }
}

void barth_jespersen_pass(const Mesh& mesh, const double* q, const double* bounds,
                          double* gradients, double* frozen) {
    for (Index c = 0; c < mesh.owned_cell_count; ++c) {
        double* g = &gradients[std::size_t(c) * 15];
        const double* qc = &q[std::size_t(c) * 5];
        const double* low = &bounds[std::size_t(c) * 10];
        const double* high = low + 5;
        for (int k = 0; k < 5; ++k) {
            double factor = 1.0;
            for (Index f : mesh.faces_of_cell(c)) {
                const Vec3 d = mesh.face_centroid[f] - mesh.cell_centroid[c];
                const double d2 = g[3 * k] * d.x + g[3 * k + 1] * d.y + g[3 * k + 2] * d.z;
                if (d2 == 0.0) continue;
                const double d1 = d2 > 0.0 ? high[k] - qc[k] : low[k] - qc[k];
                const double phi = std::min(1.0, d1 / d2);
                factor = std::isfinite(phi) ? std::min(factor, std::max(phi, 0.0)) : 0.0;
            }
            for (int i = 0; i < 3; ++i)
                g[3 * k + i] *= factor;
            if (frozen) frozen[std::size_t(c) * 5 + k] = factor;
        }
    }
}
} // namespace

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))
#endif
void limit_gradients(const Mesh& mesh, Limiter limiter, const std::vector<double>& scales,
                     const double* reference, const std::vector<double>& q,
                     const std::vector<double>& bounds, std::vector<double>& gradients,
                     std::vector<double>* frozen, bool use_frozen) {
    if (limiter == Limiter::none) return;
    if (frozen && frozen->size() != std::size_t(mesh.owned_cell_count) * 5)
        frozen->assign(std::size_t(mesh.owned_cell_count) * 5, 1.0);
    if (use_frozen && frozen) {
        for (Index c = 0; c < mesh.owned_cell_count; ++c)
            for (int k = 0; k < 5; ++k)
                for (int i = 0; i < 3; ++i)
                    gradients[std::size_t(c) * 15 + 3 * k + i] *= (*frozen)[std::size_t(c) * 5 + k];
        return;
    }
    double* factors = frozen ? frozen->data() : nullptr;
    if (limiter == Limiter::barth_jespersen)
        barth_jespersen_pass(mesh, q.data(), bounds.data(), gradients.data(), factors);
    else
        venkatakrishnan_pass(mesh, scales, reference, q.data(), bounds.data(), gradients.data(),
                             factors);
}

} // namespace spinflex
