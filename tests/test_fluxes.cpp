// Numerical fluxes and boundary states: consistency with the physical ALE flux,
// Galilean invariance with the grid, upwinding in supersonic flow, far-field and wall
// states.
#include "flow/bc/boundary_condition.hpp"
#include "flow/flux/flux.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace spinflex;

namespace {

const GasModel air;

Primitive random_state(std::mt19937& random) {
    std::uniform_real_distribution<double> u(-300.0, 300.0), rho(0.2, 2.0), p(2e4, 2e5);
    return {rho(random), {u(random), u(random), u(random)}, p(random)};
}

Vec3 random_normal(std::mt19937& random) {
    std::normal_distribution<double> g;
    Vec3 n{g(random), g(random), g(random)};
    return n * (1.0 / norm(n));
}

double scale_of(const FlowVector& f) {
    double s = 0.0;
    for (double v : f)
        s = std::max(s, std::abs(v));
    return s;
}

// Galilean map of fluxes (and conservative states) for a translation v of flow and grid.
FlowVector galilean(const FlowVector& f, const Vec3& v) {
    const Vec3 momentum{f[1], f[2], f[3]};
    const Vec3 moved = momentum + v * f[0];
    return {f[0], moved.x, moved.y, moved.z, f[4] + dot(v, momentum) + 0.5 * dot(v, v) * f[0]};
}

} // namespace

TEST(Fluxes, ConsistentWithThePhysicalFlux) {
    std::mt19937 random(7);
    for (const char* name : {"roe", "ausm_plus", "rusanov"}) {
        const NumericalFlux flux = numerical_flux(name);
        for (int trial = 0; trial < 200; ++trial) {
            const Primitive q = random_state(random);
            const Vec3 n = random_normal(random);
            const double grid = std::uniform_real_distribution<double>(-100.0, 100.0)(random);
            const FlowVector exact = physical_flux(q, n, grid, air);
            const FlowVector numerical = flux(q, q, n, grid, air);
            for (int k = 0; k < 5; ++k)
                ASSERT_NEAR(numerical[k], exact[k], 1e-13 * scale_of(exact))
                    << name << " component " << k;
        }
    }
}

TEST(Fluxes, JacobianProductIsTheDerivativeOfThePhysicalFlux) {
    // Against a central difference of the flux along dU: its error is h^2/6 times the
    // third derivative, of relative size about 1e-10 for h = 1e-5 (the state scale is 1),
    // far below the 1e-7 asked.
    std::mt19937 random(11);
    std::normal_distribution<double> g;
    for (int trial = 0; trial < 200; ++trial) {
        const Primitive q = random_state(random);
        const Vec3 n = random_normal(random);
        const double grid = std::uniform_real_distribution<double>(-100.0, 100.0)(random);
        const FlowVector u = conservative(q, air);
        double du[5];
        for (int k = 0; k < 5; ++k)
            du[k] = g(random) * std::abs(u[k] == 0.0 ? 1.0 : u[k]);
        const double h = 1e-5;
        FlowVector plus, minus;
        for (int k = 0; k < 5; ++k)
            plus[k] = u[k] + h * du[k], minus[k] = u[k] - h * du[k];
        const FlowVector fp = physical_flux(primitive(plus, air), n, grid, air);
        const FlowVector fm = physical_flux(primitive(minus, air), n, grid, air);
        const FlowVector product = physical_flux_jacobian_product(q, u.data(), du, n, grid, air);
        FlowVector difference;
        for (int k = 0; k < 5; ++k)
            difference[k] = (fp[k] - fm[k]) / (2 * h);
        for (int k = 0; k < 5; ++k)
            ASSERT_NEAR(product[k], difference[k], 1e-7 * scale_of(difference)) << k;
    }
}

TEST(Fluxes, GalileanInvariantWithTheGrid) {
    std::mt19937 random(11);
    for (const char* name : {"roe", "ausm_plus", "rusanov"}) {
        const NumericalFlux flux = numerical_flux(name);
        for (int trial = 0; trial < 200; ++trial) {
            const Primitive left = random_state(random), right = random_state(random);
            const Vec3 n = random_normal(random);
            const Vec3 v{150.0 * std::sin(trial), -80.0, 40.0 * std::cos(trial)};
            const FlowVector at_rest = flux(left, right, n, 0.0, air);
            Primitive l2 = left, r2 = right;
            l2.velocity += v, r2.velocity += v;
            const FlowVector moving = flux(l2, r2, n, dot(v, n), air);
            const FlowVector expected = galilean(at_rest, v);
            for (int k = 0; k < 5; ++k)
                ASSERT_NEAR(moving[k], expected[k], 1e-10 * scale_of(expected))
                    << name << " component " << k;
        }
    }
}

TEST(Fluxes, RoeAndAusmPlusAreFullyUpwindInSupersonicFlow) {
    const Primitive left{1.0, {800.0, 20.0, 0.0}, 1e5}, right{1.2, {750.0, 0.0, 10.0}, 1.3e5};
    const Vec3 n{1.0, 0.0, 0.0};
    for (const char* name : {"roe", "ausm_plus"}) {
        const FlowVector f = numerical_flux(name)(left, right, n, 0.0, air);
        const FlowVector exact = physical_flux(left, n, 0.0, air);
        for (int k = 0; k < 5; ++k)
            EXPECT_NEAR(f[k], exact[k], 1e-12 * scale_of(exact)) << name << " " << k;
    }
}

TEST(BoundaryStates, FarFieldKeepsTheFreeStreamAndWallsCarryNoMass) {
    std::mt19937 random(3);
    for (int trial = 0; trial < 100; ++trial) {
        const Primitive q = random_state(random);
        const Vec3 n = random_normal(random);
        const double grid = std::uniform_real_distribution<double>(-50.0, 50.0)(random);
        const Primitive ghost = farfield_ghost(q, q, n, grid, air);
        EXPECT_NEAR(ghost.density, q.density, 1e-12 * q.density);
        EXPECT_NEAR(ghost.pressure, q.pressure, 1e-12 * q.pressure);
        EXPECT_LT(norm(ghost.velocity - q.velocity), 1e-9 * (1 + norm(q.velocity)));
        const FlowVector wall = slip_wall_flux(q, n, grid);
        EXPECT_EQ(wall[0], 0.0);
        EXPECT_DOUBLE_EQ(wall[4], q.pressure * grid);
        // The reflected ghost has the opposite relative normal velocity.
        const Primitive mirror = slip_wall_ghost(q, n, grid);
        EXPECT_NEAR(dot(mirror.velocity, n) - grid, -(dot(q.velocity, n) - grid), 1e-10);
    }
    // Subsonic far field: outflow takes the entropy of the interior, inflow that of the free
    // stream.
    const Primitive inside{1.0, {100.0, 0.0, 0.0}, 1e5}, outside{1.1, {120.0, 0.0, 0.0}, 1.05e5};
    const Primitive out = farfield_ghost(inside, outside, {1, 0, 0}, 0.0, air);
    EXPECT_NEAR(out.pressure / std::pow(out.density, 1.4),
                inside.pressure / std::pow(inside.density, 1.4), 1e-9);
    const Primitive in = farfield_ghost(inside, outside, {-1, 0, 0}, 0.0, air);
    EXPECT_NEAR(in.pressure / std::pow(in.density, 1.4),
                outside.pressure / std::pow(outside.density, 1.4), 1e-9);
}
