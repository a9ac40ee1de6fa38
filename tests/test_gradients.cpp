// The least-squares gradient stencil against its definition, the gradients against a
// linear field (which weighted least squares reproduces exactly), and the slope limiters
// against their defining properties and formula, on a mixed-element box (tetrahedra,
// prisms, pyramids, hexahedra) and the tiny missile.
#include "flow/gradients.hpp"
#include "mesh/readers/mesh_reader.hpp"
#include "test_support.hpp"

#include <Eigen/Dense>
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

// A jump across a plane (another for each variable) on top of the linear field: the
// limiters act near the jump.
double jump(int k, const Vec3& x) {
    const double across = x.x * (1.0 + 0.2 * k) - x.y * (0.5 - 0.1 * k) + 0.3 * x.z - 0.1 * k;
    return linear(k, x) + (5.0 + std::abs(offset[k])) * std::tanh(across / 0.05);
}

struct LimiterCase {
    Mesh mesh;
    GradientStencil stencil;
    std::vector<double> q, ghosts, gradients, bounds;
};

LimiterCase limiter_case(const char* name) {
    LimiterCase c{read_mesh(test::mesh(name)), {}, {}, {}, {}, {}};
    c.stencil = node_stencil(c.mesh);
    compute_least_squares_coefficients(c.mesh, c.stencil);
    c.q.resize(std::size_t(c.mesh.cell_count()) * 5);
    for (Index i = 0; i < c.mesh.cell_count(); ++i)
        for (int k = 0; k < 5; ++k)
            c.q[5 * i + k] = jump(k, c.mesh.cell_centroid[i]);
    c.ghosts.resize(std::size_t(c.mesh.boundary_face_count()) * 5);
    for (Index b = 0; b < c.mesh.boundary_face_count(); ++b)
        for (int k = 0; k < 5; ++k)
            c.ghosts[5 * b + k] = jump(k, c.mesh.face_centroid[c.mesh.interior_face_count + b]);
    least_squares_gradients(c.mesh, c.stencil, c.q, c.ghosts, c.gradients, &c.bounds);
    return c;
}

// The largest excursion of a limited reconstruction q_c + g . (x_f - x_c) beyond the
// stencil's bounds over all cells, variables and faces, over the variable's range; and
// how many factors are below 1.
std::pair<double, int> excursion(const LimiterCase& c, const std::vector<double>& gradients,
                                 const std::vector<double>& factors) {
    double worst = 0.0;
    int limited = 0;
    for (Index i = 0; i < c.mesh.owned_cell_count; ++i)
        for (int k = 0; k < 5; ++k) {
            limited += factors[5 * i + k] < 1.0;
            const double low = c.bounds[10 * i + k], high = c.bounds[10 * i + 5 + k];
            const double range = std::max(high - low, 1e-300);
            for (Index f : c.mesh.faces_of_cell(i)) {
                const Vec3 d = c.mesh.face_centroid[f] - c.mesh.cell_centroid[i];
                const double* g = &gradients[15 * i + 3 * k];
                const double value = c.q[5 * i + k] + g[0] * d.x + g[1] * d.y + g[2] * d.z;
                worst = std::max(worst, std::max(value - high, low - value) / range);
            }
        }
    return {worst, limited};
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

// Barth-Jespersen, and Venkatakrishnan without smoothing (phi(y) <= min(1, y) for the ratio
// y = d1/d2 of the room to the bound and the unlimited change), keep every face's
// reconstruction within the stencil's bounds; round-off allows 1e-12 of the variable's
// range (an unlimited jump overshoots by about 0.3 of it here).
TEST(SlopeLimiters, KeepEveryFaceValueWithinTheStencilBounds) {
    for (const char* name : {"mixed_box.msh", "missile_tiny.msh"}) {
        const LimiterCase c = limiter_case(name);
        const std::vector<double> no_smoothing(std::size_t(c.mesh.owned_cell_count), 0.0);
        const std::vector<double> ones(std::size_t(c.mesh.owned_cell_count) * 5, 1.0);
        const double reference[5] = {1.0, 1.0, 1.0, 1.0, 1.0};
        EXPECT_GT(excursion(c, c.gradients, ones).first, 0.1) << name << ": nothing to limit";
        for (const Limiter limiter : {Limiter::barth_jespersen, Limiter::venkatakrishnan}) {
            std::vector<double> gradients = c.gradients, factors;
            limit_gradients(c.mesh, limiter, no_smoothing, reference, c.q, c.bounds, gradients,
                            &factors, false);
            const auto [worst, limited] = excursion(c, gradients, factors);
            EXPECT_LT(worst, 1e-12) << name << " limiter " << int(limiter);
            EXPECT_GT(limited, 10) << name << " limiter " << int(limiter);
            for (double factor : factors) {
                ASSERT_GE(factor, 0.0);
                ASSERT_LE(factor, 1.0);
            }
        }
    }
}

// Venkatakrishnan with smoothing against the formula evaluated here face by face in its
// textbook form, phi = (d1^2 + eps^2 + 2 d1 d2) / (d1^2 + 2 d2^2 + d1 d2 + eps^2) (the
// solver's is the same with d2 multiplied into numerator and denominator: equal to 1e-14),
// each variable with its own epsilon^2 = (K h)^3 ref_k^2; the frozen factors reapplied give
// the live pass's gradients bit for bit; `none` changes nothing.
TEST(SlopeLimiters, VenkatakrishnanFactorsFollowTheFormulaAndFreezeExactly) {
    for (const char* name : {"mixed_box.msh", "missile_tiny.msh"}) {
        const LimiterCase c = limiter_case(name);
        const std::vector<double> scales = venkatakrishnan_scales(c.mesh, 5.0);
        const double reference[5] = {1.5, 40.0, 6.0, 5.0, 1e5};
        std::vector<double> live = c.gradients, factors;
        limit_gradients(c.mesh, Limiter::venkatakrishnan, scales, reference, c.q, c.bounds, live,
                        &factors, false);
        int limited = 0;
        for (Index i = 0; i < c.mesh.owned_cell_count; ++i)
            for (int k = 0; k < 5; ++k) {
                const double epsilon2 = scales[i] * reference[k] * reference[k];
                const double* g = &c.gradients[15 * i + 3 * k];
                double expected = 1.0;
                for (Index f : c.mesh.faces_of_cell(i)) {
                    const Vec3 d = c.mesh.face_centroid[f] - c.mesh.cell_centroid[i];
                    const double d2 = g[0] * d.x + g[1] * d.y + g[2] * d.z;
                    if (d2 == 0.0) continue;
                    const double d1 = (d2 > 0.0 ? c.bounds[10 * i + 5 + k] : c.bounds[10 * i + k]) -
                                      c.q[5 * i + k];
                    const double phi = (d1 * d1 + epsilon2 + 2.0 * d1 * d2) /
                                       (d1 * d1 + 2.0 * d2 * d2 + d1 * d2 + epsilon2);
                    expected = std::min(expected, std::max(phi, 0.0));
                }
                limited += expected < 1.0 - 1e-6;
                ASSERT_NEAR(factors[5 * i + k], expected, 1e-14)
                    << name << " cell " << i << " variable " << k;
                for (int j = 0; j < 3; ++j)
                    ASSERT_EQ(live[15 * i + 3 * k + j],
                              c.gradients[15 * i + 3 * k + j] * factors[5 * i + k]);
            }
        EXPECT_GT(limited, 10) << name;
        std::vector<double> frozen = c.gradients;
        limit_gradients(c.mesh, Limiter::venkatakrishnan, scales, reference, c.q, c.bounds, frozen,
                        &factors, true);
        EXPECT_EQ(frozen, live) << name;
        std::vector<double> unlimited = c.gradients;
        limit_gradients(c.mesh, Limiter::none, scales, reference, c.q, c.bounds, unlimited,
                        &factors, false);
        EXPECT_EQ(unlimited, c.gradients) << name;
    }
}

// The coefficients against their definition c_m = M^-1 w_m d_m (M = sum w d d^T, w = 1 /
// |d|^2) evaluated here in double with Eigen's general inverse: the stored floats differ
// by their rounding (6e-8 relative) and the sums' order; 1e-6 of the cell's largest
// coefficient leaves a margin and catches a wrong cofactor, weight or member.
TEST(LeastSquaresGradients, CoefficientsFollowTheirDefinition) {
    for (const char* name : {"mixed_box.msh", "missile_tiny.msh"}) {
        const Mesh mesh = read_mesh(test::mesh(name));
        GradientStencil stencil = node_stencil(mesh);
        compute_least_squares_coefficients(mesh, stencil);
        double worst = 0.0;
        for (Index c = 0; c < mesh.owned_cell_count; ++c) {
            std::vector<Eigen::Vector3d> weighted;
            Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
            for (Index m = stencil.offsets[c]; m < stencil.offsets[c + 1]; ++m) {
                const Index member = stencil.members[m];
                const Vec3& x = member >= 0
                                    ? mesh.cell_centroid[member]
                                    : mesh.face_centroid[mesh.interior_face_count - 1 - member];
                const Vec3 d = x - mesh.cell_centroid[c];
                const Eigen::Vector3d e(d.x, d.y, d.z);
                weighted.push_back(e / e.squaredNorm());
                M += weighted.back() * e.transpose();
            }
            const Eigen::Matrix3d inverse = M.inverse();
            double largest = 0.0, error = 0.0;
            for (std::size_t k = 0; k < weighted.size(); ++k) {
                const Eigen::Vector3d expected = inverse * weighted[k];
                const float* got = &stencil.coefficients[3 * (std::size_t(stencil.offsets[c]) + k)];
                for (int i = 0; i < 3; ++i) {
                    largest = std::max(largest, std::abs(expected[i]));
                    error = std::max(error, std::abs(double(got[i]) - expected[i]));
                }
            }
            worst = std::max(worst, error / largest);
        }
        EXPECT_LT(worst, 1e-6) << name;
        std::printf("%s: coefficients within %.2e of their definition\n", name, worst);
    }
}
