// How a physical step starts (flow/step_start.hpp): the quadratic extrapolation of three
// time levels is exact for a state quadratic in time (the linear one for a linear state)
// and falls back, cell by cell, to the linear one where the levels jump or it would halve
// the density or pressure, and then to U^n; the relaxed limiter factor never exceeds the live one,
// is the live one at relaxation 1, and damps the step-to-step alternation of a limiter that the
// live one keeps up.
#include "flow/step_start.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace spinflex;

namespace {

// A conservative state c0 + c1 t + c2 t^2, component by component.
void conservative_at(double t, const double* c0, const double* c1, const double* c2, double* u) {
    for (int k = 0; k < 5; ++k)
        u[k] = c0[k] + t * (c1[k] + t * c2[k]);
}

} // namespace

TEST(StepStart, TheQuadraticExtrapolationIsExactForAStateQuadraticInTime) {
    const GasModel gas;
    // Conservative components quadratic in t (a positive density and energy throughout).
    const double c0[5] = {1.2, 30.0, -4.0, 2.5, 2.6e5};
    const double c1[5] = {-0.5, 11.0, 3.0, -7.0, 1.0e4};
    const double c2[5] = {0.3, -6.0, 1.5, 2.0, -3.0e3};
    double u_nm2[5], u_nm1[5], u_n[5], u_next[5], start[5];
    conservative_at(-2e-2, c0, c1, c2, u_nm2);
    conservative_at(-1e-2, c0, c1, c2, u_nm1);
    conservative_at(0.0, c0, c1, c2, u_n);
    conservative_at(1e-2, c0, c1, c2, u_next);
    EXPECT_EQ(extrapolated_cell_state(u_n, u_nm1, u_nm2, gas, start), 2);
    for (int k = 0; k < 5; ++k)
        EXPECT_NEAR(start[k], u_next[k], 1e-12 * std::abs(u_next[k])) << k;
    // The linear one misses the curvature by c2 dt^2 (and is exact without it).
    EXPECT_EQ(extrapolated_cell_state(u_n, u_nm1, nullptr, gas, start), 1);
    for (int k = 0; k < 5; ++k)
        EXPECT_NEAR(start[k] - u_next[k], -2.0 * c2[k] * 1e-4, 1e-9 * std::abs(u_next[k])) << k;
}

TEST(StepStart, AnExtrapolationThatWouldHalveTheDensityFallsBackCellByCell) {
    const GasModel gas;
    const double u_n[5] = {1.0, 0.0, 0.0, 0.0, 2.5};    // rho 1, at rest, p 1
    const double u_nm1[5] = {1.3, 0.0, 0.0, 0.0, 3.25}; // linear: rho 0.7 (kept)
    const double u_nm2[5] = {1.32, 0.0, 0.0, 0.0, 3.3}; // quadratic: rho 0.42 (refused)
    double start[5];
    EXPECT_EQ(extrapolated_cell_state(u_n, u_nm1, u_nm2, gas, start), 1);
    EXPECT_NEAR(start[0], 0.7, 1e-14);
    const double steep[5] = {1.6, 0.0, 0.0, 0.0, 4.0}; // linear: rho 0.4 (refused too)
    EXPECT_EQ(extrapolated_cell_state(u_n, steep, steep, gas, start), 0);
    for (int k = 0; k < 5; ++k)
        EXPECT_EQ(start[k], u_n[k]) << k;
}

TEST(StepStart, AHistoryThatJumpsTakesTheLinearStart) {
    // The quadratic term above the last step's change (here 0.3 against 0.1 in density):
    // the levels jump rather than curve, and the linear start is taken.
    const GasModel gas;
    const double u_n[5] = {1.0, 0.0, 0.0, 0.0, 2.5};
    const double u_nm1[5] = {0.9, 0.0, 0.0, 0.0, 2.5};
    const double u_nm2[5] = {1.1, 0.0, 0.0, 0.0, 2.5};
    double start[5];
    EXPECT_EQ(extrapolated_cell_state(u_n, u_nm1, u_nm2, gas, start), 1);
    EXPECT_NEAR(start[0], 1.1, 1e-14);
    // A smooth one (second difference 0.02 against 0.1) takes the quadratic start.
    const double smooth_nm2[5] = {0.82, 0.0, 0.0, 0.0, 2.5};
    EXPECT_EQ(extrapolated_cell_state(u_n, u_nm1, smooth_nm2, gas, start), 2);
    EXPECT_NEAR(start[0], 1.12, 1e-14);
}

TEST(StepStart, TheRelaxedLimiterFactorIsAtMostTheLiveOne) {
    for (double previous : {0.0, 0.2, 0.5, 0.9, 1.0})
        for (double live : {0.0, 0.1, 0.5, 0.95, 1.0}) {
            EXPECT_EQ(relaxed_limiter_factor(previous, live, 1.0), live);
            const double relaxed = relaxed_limiter_factor(previous, live, 0.5);
            EXPECT_LE(relaxed, live);
            EXPECT_GE(relaxed, std::min(previous, live));
            // A rising factor rises half way; a falling one falls at once.
            EXPECT_DOUBLE_EQ(relaxed, live >= previous ? 0.5 * (previous + live) : live);
        }
}

TEST(StepStart, TheRelaxationDampsALimiterThatAlternatesBetweenSteps) {
    // A model of the missile's fin cells: the live factor of the next step is
    // phi* - g (phi - phi*), the limiter answering the flow its own last factor made.
    // With g = 1 the live limiter alternates for ever (0.3 <-> 0.8 about 0.55); relaxed by
    // 1/2 it settles at phi* within a few steps, for every gain up to 1.
    const double fixed = 0.55;
    for (double gain : {0.5, 0.9, 1.0}) {
        double live_only = 0.8, relaxed = 0.8;
        for (int step = 0; step < 20; ++step) {
            live_only = fixed - gain * (live_only - fixed);
            relaxed = relaxed_limiter_factor(relaxed, fixed - gain * (relaxed - fixed), 0.5);
        }
        EXPECT_LT(std::abs(relaxed - fixed), 1e-6) << "gain " << gain;
        if (gain == 1.0) {
            EXPECT_NEAR(std::abs(live_only - fixed), 0.25, 1e-12);
        }
    }
}
