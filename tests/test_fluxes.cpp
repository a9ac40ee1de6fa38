// Numerical fluxes and boundary states: consistency with the physical ALE flux,
// Galilean invariance with the grid, upwinding in supersonic flow, far-field and wall
// states.
#include "flow/bc/boundary_condition.hpp"
#include "flow/flux/flux.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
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

namespace {
// d flux / d q_k by central differences in the primitive variables (steps 1e-6 of each
// variable's scale: relative error about 1e-10, the third derivative's).
void central_primitive_derivatives(const std::function<FlowVector(const Primitive&)>& flux,
                                   const Primitive& q, FlowVector* columns) {
    const double scale = norm(q.velocity) + 300.0;
    const double steps[5] = {1e-6 * q.density, 1e-6 * scale, 1e-6 * scale, 1e-6 * scale,
                             1e-6 * q.pressure};
    for (int k = 0; k < 5; ++k) {
        Primitive plus = q, minus = q;
        double* p[5] = {&plus.density, &plus.velocity.x, &plus.velocity.y, &plus.velocity.z,
                        &plus.pressure};
        double* m[5] = {&minus.density, &minus.velocity.x, &minus.velocity.y, &minus.velocity.z,
                        &minus.pressure};
        *p[k] += steps[k], *m[k] -= steps[k];
        const FlowVector fp = flux(plus), fm = flux(minus);
        for (int r = 0; r < 5; ++r)
            columns[k][r] = (fp[r] - fm[r]) / (2.0 * steps[k]);
    }
}

// The largest entry of a - b over the largest of scale's: a Roe side's derivatives vanish
// in a supersonic flow from the other side, so they are measured on the physical flux's.
double largest_column_error(const FlowVector* a, const FlowVector* b, const FlowVector* scale) {
    double error = 0.0, size = 0.0;
    for (int k = 0; k < 5; ++k)
        for (int r = 0; r < 5; ++r)
            error = std::max(error, std::abs(a[k][r] - b[k][r])),
            size = std::max(size, std::abs(scale[k][r]));
    return error / size;
}
} // namespace

TEST(Fluxes, PrimitiveDerivativesOfThePhysicalAndTheFrozenDissipationRoeFlux) {
    // The physical flux's columns are exact for any state; the Roe flux's, with |A| of the
    // Roe average held fixed, are exact where the two states agree (the dissipation's
    // change with the average multiplies U_R - U_L = 0) - away from the entropy fix's kink
    // at |lambda| = delta, which random states miss - and off by O(|U_R - U_L|) otherwise.
    std::mt19937 random(13);
    double largest_apart = 0.0;
    for (int trial = 0; trial < 200; ++trial) {
        const Primitive q = random_state(random), other = random_state(random);
        const Vec3 n = random_normal(random);
        const double grid = std::uniform_real_distribution<double>(-100.0, 100.0)(random);
        FlowVector analytic[5], difference[5];
        physical_flux_primitive_derivatives(q, n, grid, air, analytic);
        central_primitive_derivatives(
            [&](const Primitive& s) { return physical_flux(s, n, grid, air); }, q, difference);
        ASSERT_LT(largest_column_error(analytic, difference, difference), 1e-7) << trial;
        FlowVector left[5], right[5];
        roe_flux_primitive_derivatives(q, q, n, grid, air, left, right);
        central_primitive_derivatives(
            [&](const Primitive& s) { return roe_flux(s, q, n, grid, air); }, q, difference);
        ASSERT_LT(largest_column_error(left, difference, analytic), 1e-6) << trial;
        central_primitive_derivatives(
            [&](const Primitive& s) { return roe_flux(q, s, n, grid, air); }, q, difference);
        ASSERT_LT(largest_column_error(right, difference, analytic), 1e-6) << trial;
        roe_flux_primitive_derivatives(q, other, n, grid, air, left, right);
        central_primitive_derivatives(
            [&](const Primitive& s) { return roe_flux(s, other, n, grid, air); }, q, difference);
        largest_apart = std::max(largest_apart, largest_column_error(left, difference, analytic));
    }
    EXPECT_GT(largest_apart, 1e-3); // the frozen |A| is an approximation between states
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

namespace {
// The fluxes as their papers write them, one operation per symbol: AUSM+'s split
// functions by the sign of the wave, Roe's as in the solver today. A guard for faster
// rewrites of the solver's forms (one with fewer divisions was checked this way in session
// 17 and not kept: 1 % of a wing step).
double harten(double lambda, double delta) {
    const double magnitude = std::abs(lambda);
    return magnitude >= delta ? magnitude : (lambda * lambda + delta * delta) / (2.0 * delta);
}

FlowVector roe_by_definition(const Primitive& L, const Primitive& R, const Vec3& n, double grid) {
    const FlowVector fl = physical_flux(L, n, grid, air), fr = physical_flux(R, n, grid, air);
    const double sl = std::sqrt(L.density), sr = std::sqrt(R.density);
    const double wl = sl / (sl + sr), wr = sr / (sl + sr), rho = sl * sr;
    const Vec3 u = L.velocity * wl + R.velocity * wr;
    const double H = total_enthalpy(L, air) * wl + total_enthalpy(R, air) * wr;
    const double q2 = dot(u, u), c = std::sqrt((air.gamma - 1.0) * (H - 0.5 * q2));
    const double V = dot(u, n), Vr = V - grid;
    const double dp = R.pressure - L.pressure, drho = R.density - L.density;
    const Vec3 du = R.velocity - L.velocity;
    const double dV = dot(du, n), delta = 0.1 * (std::abs(Vr) + c);
    const double a1 = harten(Vr - c, delta) * (dp - rho * c * dV) / (2.0 * c * c);
    const double a5 = harten(Vr + c, delta) * (dp + rho * c * dV) / (2.0 * c * c);
    const double a2 = harten(Vr, delta) * (drho - dp / (c * c)), a3 = harten(Vr, delta) * rho;
    const Vec3 m = (u - n * c) * a1 + u * a2 + (du - n * dV) * a3 + (u + n * c) * a5;
    const double e =
        a1 * (H - c * V) + a2 * 0.5 * q2 + a3 * (dot(u, du) - V * dV) + a5 * (H + c * V);
    const FlowVector d{a1 + a2 + a5, m.x, m.y, m.z, e};
    FlowVector flux;
    for (int k = 0; k < 5; ++k)
        flux[k] = 0.5 * (fl[k] + fr[k] - d[k]);
    return flux;
}

// Liou's split Mach numbers and pressures (alpha = 3/16, beta = 1/8).
double mach_split(double M, double sign) {
    if (std::abs(M) >= 1.0) return 0.5 * (M + sign * std::abs(M));
    return sign * 0.25 * (M + sign) * (M + sign) + sign * 0.125 * (M * M - 1.0) * (M * M - 1.0);
}
double pressure_split(double M, double sign) {
    if (std::abs(M) >= 1.0) return sign * M > 0.0 ? 1.0 : 0.0;
    return 0.25 * (M + sign) * (M + sign) * (2.0 - sign * M) +
           sign * 0.1875 * M * (M * M - 1.0) * (M * M - 1.0);
}

FlowVector ausm_plus_by_definition(const Primitive& L, const Primitive& R, const Vec3& n,
                                   double grid) {
    const double c = 0.5 * (sound_speed(L, air) + sound_speed(R, air));
    const double Ml = (dot(L.velocity, n) - grid) / c, Mr = (dot(R.velocity, n) - grid) / c;
    const double m = mach_split(Ml, 1.0) + mach_split(Mr, -1.0);
    const double p = pressure_split(Ml, 1.0) * L.pressure + pressure_split(Mr, -1.0) * R.pressure;
    const Primitive& up = m >= 0.0 ? L : R;
    const double mass = c * m * up.density, H = total_enthalpy(up, air);
    return {mass, mass * up.velocity.x + p * n.x, mass * up.velocity.y + p * n.y,
            mass * up.velocity.z + p * n.z, mass * H + p * grid};
}
} // namespace

// Subsonic and supersonic pairs of states in all directions, moving faces: the solver's
// forms agree with the definitions to round-off (1e-12 of the flux's scale: a few hundred
// operations of relative error 1e-16 on terms up to 1e3 times the result; a wrong sign or
// factor in any wave gives 1e-3 or more).
TEST(Fluxes, RoeAndAusmPlusFollowTheirDefinitions) {
    std::mt19937 random(23);
    std::uniform_real_distribution<double> speed(-900.0, 900.0);
    for (int trial = 0; trial < 2000; ++trial) {
        Primitive left = random_state(random), right = random_state(random);
        if (trial % 2) { // supersonic and transonic pairs too
            left.velocity = {speed(random), speed(random), speed(random)};
            right.velocity = left.velocity + Vec3{speed(random), 0.0, 0.0} * 0.2;
        }
        const Vec3 n = random_normal(random);
        const double grid = std::uniform_real_distribution<double>(-100.0, 100.0)(random);
        const FlowVector roe = roe_flux(left, right, n, grid, air),
                         roe_expected = roe_by_definition(left, right, n, grid);
        const FlowVector ausm = ausm_plus_flux(left, right, n, grid, air),
                         ausm_expected = ausm_plus_by_definition(left, right, n, grid);
        for (int k = 0; k < 5; ++k) {
            ASSERT_NEAR(roe[k], roe_expected[k], 1e-12 * scale_of(roe_expected))
                << "Roe, trial " << trial << ", component " << k;
            ASSERT_NEAR(ausm[k], ausm_expected[k], 1e-12 * scale_of(ausm_expected))
                << "AUSM+, trial " << trial << ", component " << k;
        }
    }
}
