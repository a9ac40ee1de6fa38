// The least-squares gradient stencil against its definition, and the gradients against a
// linear field (which weighted least squares reproduces exactly), on a mixed-element box
// (tetrahedra, prisms, pyramids, hexahedra) and the tiny missile.
#include "flow/gradients.hpp"
#include "mesh/readers/mesh_reader.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

using namespace spinflex;

namespace {

// The stencil as its definition says: every other cell with a node in common (ascending),
// then the cell's boundary faces in face order.
std::vector<Index> stencil_by_definition(const Mesh& mesh, Index cell) {
    const auto nodes = mesh.nodes_of_cell(cell);
    const std::set<Index> own(nodes.begin(), nodes.end());
    std::vector<Index> members;
    for (Index other = 0; other < mesh.cell_count(); ++other) {
        if (other == cell) continue;
        for (Index n : mesh.nodes_of_cell(other))
            if (own.count(n)) {
                members.push_back(other);
                break;
            }
    }
    for (Index f : mesh.faces_of_cell(cell))
        if (mesh.face_neighbour[f] < 0) members.push_back(-1 - (f - mesh.interior_face_count));
    return members;
}

// q_k(x) = a_k + b_k . x for the five primitive variables.
constexpr double offset[5] = {1.2, 30.0, -4.0, 2.5, 1e5};
constexpr double slope[5][3] = {{0.3, -0.1, 0.05},
                                {12.0, 3.0, -7.0},
                                {-2.0, 0.5, 1.0},
                                {0.25, -0.75, 4.0},
                                {900.0, -300.0, 50.0}};
double linear(int k, const Vec3& x) {
    return offset[k] + slope[k][0] * x.x + slope[k][1] * x.y + slope[k][2] * x.z;
}

} // namespace

TEST(GradientStencil, HoldsEveryCellSharingANodeAndTheBoundaryFaces) {
    const Mesh mesh = read_mesh(test::mesh("mixed_box.msh"));
    const GradientStencil stencil = node_stencil(mesh);
    ASSERT_EQ(stencil.offsets.size(), std::size_t(mesh.owned_cell_count) + 1);
    ASSERT_EQ(stencil.members.size(), std::size_t(stencil.offsets.back()));
    for (Index c = 0; c < mesh.owned_cell_count; ++c) {
        const std::vector<Index> got(stencil.members.begin() + stencil.offsets[c],
                                     stencil.members.begin() + stencil.offsets[c + 1]);
        ASSERT_EQ(got, stencil_by_definition(mesh, c)) << "cell " << c;
    }
}

// Tolerance: the coefficients are floats (relative rounding 6e-8), so the gradient is exact
// only to about that: measured 2.0e-8 (mixed box) and 2.9e-8 (tiny missile) of the slope.
// 1e-6 leaves a margin and still catches a wrong weight or member (errors of 1e-2 to 1).
TEST(LeastSquaresGradients, ReproduceALinearFieldWithBoundsOfTheStencil) {
    for (const char* name : {"mixed_box.msh", "missile_tiny.msh"}) {
        const Mesh mesh = read_mesh(test::mesh(name));
        GradientStencil stencil = node_stencil(mesh);
        compute_least_squares_coefficients(mesh, stencil);
        std::vector<double> q(std::size_t(mesh.cell_count()) * 5);
        for (Index c = 0; c < mesh.cell_count(); ++c)
            for (int k = 0; k < 5; ++k)
                q[5 * c + k] = linear(k, mesh.cell_centroid[c]);
        std::vector<double> ghosts(std::size_t(mesh.boundary_face_count()) * 5);
        for (Index b = 0; b < mesh.boundary_face_count(); ++b)
            for (int k = 0; k < 5; ++k)
                ghosts[5 * b + k] = linear(k, mesh.face_centroid[mesh.interior_face_count + b]);
        std::vector<double> gradients, bounds;
        least_squares_gradients(mesh, stencil, q, ghosts, gradients, &bounds);
        double worst = 0.0;
        for (Index c = 0; c < mesh.owned_cell_count; ++c)
            for (int k = 0; k < 5; ++k) {
                const double scale = std::hypot(slope[k][0], slope[k][1], slope[k][2]);
                for (int i = 0; i < 3; ++i)
                    worst = std::max(worst,
                                     std::abs(gradients[15 * c + 3 * k + i] - slope[k][i]) / scale);
                double low = q[5 * c + k], high = low;
                for (Index m = stencil.offsets[c]; m < stencil.offsets[c + 1]; ++m) {
                    const Index member = stencil.members[m];
                    const double v =
                        member >= 0 ? q[5 * member + k] : ghosts[5 * (-1 - member) + k];
                    low = std::min(low, v), high = std::max(high, v);
                }
                ASSERT_EQ(bounds[10 * c + k], low) << name << " cell " << c;
                ASSERT_EQ(bounds[10 * c + 5 + k], high) << name << " cell " << c;
            }
        EXPECT_LT(worst, 1e-6) << name;
        std::printf("%s: largest gradient error %.2e of the slope\n", name, worst);
    }
}
