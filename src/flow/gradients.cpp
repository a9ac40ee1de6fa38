#include "flow/gradients.hpp"

#include "core/error.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace spinflex {

Limiter limiter_from_name(const std::string& name) {
    if (name == "venkatakrishnan") return Limiter::venkatakrishnan;
    if (name == "barth_jespersen") return Limiter::barth_jespersen;
    if (name == "none") return Limiter::none;
    throw Error("unknown limiter '" + name + "' (valid: venkatakrishnan, barth_jespersen, none)");
}

GradientStencil node_stencil(const Mesh& mesh) {
    GradientStencil stencil;
    std::vector<Index> around;
    for (Index c = 0; c < mesh.owned_cell_count; ++c) {
        around.clear();
        for (Index node : mesh.nodes_of_cell(c))
            for (Index k = mesh.node_cell_offsets[node]; k < mesh.node_cell_offsets[node + 1]; ++k)
                if (mesh.node_cells[k] != c) around.push_back(mesh.node_cells[k]);
        std::sort(around.begin(), around.end());
        around.erase(std::unique(around.begin(), around.end()), around.end());
        stencil.cells.insert(stencil.cells.end(), around.begin(), around.end());
        stencil.offsets.push_back(Index(stencil.cells.size()));
    }
    return stencil;
}

namespace {

// Calls visit(offset d, values) for every stencil member of cell c: the node
// neighbours, then the ghost states of the cell's boundary faces.
template <class Visit>
void for_each_neighbour(const Mesh& mesh, const GradientStencil& stencil, Index c,
                        const std::vector<double>& q, const std::vector<double>& ghosts,
                        Visit&& visit) {
    const Vec3& x = mesh.cell_centroid[c];
    for (Index k = stencil.offsets[c]; k < stencil.offsets[c + 1]; ++k) {
        const Index other = stencil.cells[k];
        visit(mesh.cell_centroid[other] - x, q.empty() ? nullptr : &q[std::size_t(other) * 5]);
    }
    for (Index f : mesh.faces_of_cell(c)) {
        if (mesh.face_neighbour[f] >= 0) continue;
        visit(mesh.face_centroid[f] - x,
              ghosts.empty() ? nullptr : &ghosts[std::size_t(f - mesh.interior_face_count) * 5]);
    }
}

} // namespace

std::vector<double> least_squares_matrices(const Mesh& mesh, const GradientStencil& stencil) {
    std::vector<double> inverse(std::size_t(mesh.owned_cell_count) * 9, 0.0);
    const std::vector<double> none;
    for (Index c = 0; c < mesh.owned_cell_count; ++c) {
        Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
        for_each_neighbour(mesh, stencil, c, none, none, [&](const Vec3& d, const double*) {
            const Eigen::Vector3d e(d.x, d.y, d.z);
            M += e * e.transpose() / e.squaredNorm();
        });
        // A degenerate stencil (all neighbours in a plane) gets a zero gradient: first order there.
        Eigen::Matrix3d Minv;
        bool invertible = false;
        double determinant = 0.0;
        M.computeInverseAndDetWithCheck(Minv, determinant, invertible,
                                        1e-12 * std::pow(M.trace() / 3.0, 3));
        if (!invertible || !Minv.allFinite()) Minv.setZero();
        for (int k = 0; k < 9; ++k)
            inverse[std::size_t(c) * 9 + k] = Minv.data()[k];
    }
    return inverse;
}

void least_squares_gradients(const Mesh& mesh, const GradientStencil& stencil,
                             const std::vector<double>& inverse, const std::vector<double>& q,
                             const std::vector<double>& ghosts, std::vector<double>& gradients) {
    gradients.assign(std::size_t(mesh.cell_count()) * 15, 0.0);
    for (Index c = 0; c < mesh.owned_cell_count; ++c) {
        double b[5][3] = {};
        const double* qc = &q[std::size_t(c) * 5];
        for_each_neighbour(mesh, stencil, c, q, ghosts, [&](const Vec3& d, const double* qn) {
            const double w = 1.0 / dot(d, d);
            for (int k = 0; k < 5; ++k) {
                const double dq = w * (qn[k] - qc[k]);
                b[k][0] += dq * d.x, b[k][1] += dq * d.y, b[k][2] += dq * d.z;
            }
        });
        const double* m = &inverse[std::size_t(c) * 9]; // column-major 3x3
        for (int k = 0; k < 5; ++k)
            for (int i = 0; i < 3; ++i)
                gradients[std::size_t(c) * 15 + 3 * k + i] =
                    m[i] * b[k][0] + m[3 + i] * b[k][1] + m[6 + i] * b[k][2];
    }
}

void limit_gradients(const Mesh& mesh, const GradientStencil& stencil, Limiter limiter, double K,
                     const double* reference, const std::vector<double>& q,
                     const std::vector<double>& ghosts, std::vector<double>& gradients,
                     std::vector<double>* frozen, bool use_frozen) {
    if (limiter == Limiter::none) return;
    if (frozen && frozen->size() != std::size_t(mesh.owned_cell_count) * 5)
        frozen->assign(std::size_t(mesh.owned_cell_count) * 5, 1.0);
    for (Index c = 0; c < mesh.owned_cell_count; ++c) {
        double* g = &gradients[std::size_t(c) * 15];
        if (use_frozen && frozen) {
            for (int k = 0; k < 5; ++k)
                for (int i = 0; i < 3; ++i)
                    g[3 * k + i] *= (*frozen)[std::size_t(c) * 5 + k];
            continue;
        }
        const double* qc = &q[std::size_t(c) * 5];
        double low[5], high[5];
        for (int k = 0; k < 5; ++k)
            low[k] = high[k] = qc[k];
        for_each_neighbour(mesh, stencil, c, q, ghosts, [&](const Vec3&, const double* qn) {
            for (int k = 0; k < 5; ++k)
                low[k] = std::min(low[k], qn[k]), high[k] = std::max(high[k], qn[k]);
        });
        const double h = std::cbrt(mesh.cell_volume[c]);
        const double kh3 = std::pow(K * h, 3);
        for (int k = 0; k < 5; ++k) {
            double factor = 1.0;
            const double epsilon2 = kh3 * reference[k] * reference[k];
            for (Index f : mesh.faces_of_cell(c)) {
                const Vec3 d = mesh.face_centroid[f] - mesh.cell_centroid[c];
                const double d2 = g[3 * k] * d.x + g[3 * k + 1] * d.y + g[3 * k + 2] * d.z;
                if (d2 == 0.0) continue;
                const double d1 = d2 > 0.0 ? high[k] - qc[k] : low[k] - qc[k];
                double phi;
                if (limiter == Limiter::barth_jespersen) {
                    phi = std::min(1.0, d1 / d2);
                } else {
                    const double num = (d1 * d1 + epsilon2) * d2 + 2.0 * d2 * d2 * d1;
                    const double den = d1 * d1 + 2.0 * d2 * d2 + d1 * d2 + epsilon2;
                    phi = num / (den * d2);
                }
                if (std::isfinite(phi))
                    factor = std::min(factor, std::max(phi, 0.0));
                else
                    factor = 0.0;
            }
            for (int i = 0; i < 3; ++i)
                g[3 * k + i] *= factor;
            if (frozen) (*frozen)[std::size_t(c) * 5 + k] = factor;
        }
    }
}

} // namespace spinflex
