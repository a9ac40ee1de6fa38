// Hybrid linear multistep integrator: second-order convergence against the exact
// solution of a forced, damped, gyroscopic, aeroelastically fed-back 2-DOF system;
// exact energy (Jacobi integral) of the free spinning system; checkpoint/restore.
#include "structure/exact_integrator.hpp"
#include "structure/hlm_integrator.hpp"

#include <gtest/gtest.h>

#include <unsupported/Eigen/MatrixFunctions>

#include <cmath>

using namespace spinflex;

namespace {

// Two modes of 3 and 3.4 rad/s with damping, coupled by spin 0.8 rad/s (two unit masses
// on the y and z axes of a ring, as a spinning pair).
ModalModel two_mode_model(double damping) {
    ModalModel model;
    model.name = "2-DOF";
    model.frequencies_rad_per_s = Eigen::Vector2d(3.0, 3.4);
    model.generalized_masses_kg = Eigen::Vector2d(1.0, 1.0);
    model.damping_ratios = Eigen::Vector2d(damping, damping);
    model.lumped.positions_m = {{0.5, 0, 0}, {-0.5, 0, 0}};
    model.lumped.masses_kg = {0.5, 0.5};
    model.lumped.shapes = {{{0, 1, 0}, {0, 1, 0}}, {{0, 0, 1}, {0, 0, 1}}};
    return model;
}

AngularMotion spin(double rate) {
    AngularMotion motion;
    motion.omega_rad_per_s = Eigen::Vector3d(rate, 0, 0);
    return motion;
}

// "Aerodynamic" force: feedback on the state (so the predictor matters) plus forcing.
const Eigen::Matrix<double, 2, 4> feedback =
    (Eigen::Matrix<double, 2, 4>() << 0.6, -0.3, 0.1, 0.0, 0.2, 0.4, 0.0, 0.15).finished();
const Eigen::Vector2d forcing(1.0, -0.5);
constexpr double forcing_frequency = 2.1; // rad/s

Eigen::VectorXd force(const Eigen::VectorXd& x, double t) {
    return -feedback * x + forcing * std::sin(forcing_frequency * t);
}

// Exact solution: the feedback goes into A, the sinusoidal forcing into two oscillator
// states [s; c] of an augmented linear system.
Eigen::VectorXd exact_solution(const AeroelasticEquations& equations, const Eigen::VectorXd& x0,
                               double T) {
    const Eigen::MatrixXd A = equations.A() - equations.B() * feedback;
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(6, 6);
    M.topLeftCorner(4, 4) = A;
    M.block(0, 4, 4, 1) = equations.B() * forcing;
    M(4, 5) = forcing_frequency;
    M(5, 4) = -forcing_frequency;
    Eigen::VectorXd z = Eigen::VectorXd::Zero(6);
    z.head(4) = x0;
    z[5] = 1.0; // s(0) = 0, c(0) = 1
    return ((M * T).exp() * z).head(4);
}

Eigen::VectorXd integrate(AeroelasticEquations equations, const Eigen::VectorXd& x0, double dt,
                          int steps) {
    HlmIntegrator hlm(std::move(equations), dt, x0, force(x0, 0.0));
    for (int n = 0; n < steps; ++n) {
        const Eigen::VectorXd predicted = hlm.predict();
        hlm.correct(force(predicted, hlm.time() + dt));
    }
    return hlm.state();
}

} // namespace

TEST(HlmIntegrator, SecondOrderConvergenceOnAForcedDampedGyroscopicSystem) {
    AeroelasticEquations equations(two_mode_model(0.05));
    equations.set_motion(spin(0.8));
    const Eigen::Vector4d x0(0.3, -0.2, 0.1, 0.4);
    const double T = 8.0;
    const Eigen::VectorXd exact = exact_solution(equations, x0, T);
    double previous = 0.0;
    for (int level = 0; level < 4; ++level) {
        const int steps = 100 << level;
        const double error = (integrate(equations, x0, T / steps, steps) - exact).norm();
        if (level > 0) {
            const double ratio = previous / error;
            EXPECT_GT(ratio, 3.6) << "steps " << steps;
            EXPECT_LT(ratio, 4.4) << "steps " << steps;
        }
        previous = error;
    }
    EXPECT_LT(previous, 2e-3 * exact.norm()); // 800 steps of 0.01 s: omega dt = 0.034
}

TEST(HlmIntegrator, FreeSpinningSystemKeepsItsJacobiIntegral) {
    AeroelasticEquations equations(two_mode_model(0.0));
    equations.set_motion(spin(0.8));
    const Eigen::Vector4d x0(1.0, 0.0, 0.0, 0.5);
    const Eigen::MatrixXd& K = equations.stiffness();
    auto energy = [&](const Eigen::VectorXd& x) {
        const Eigen::VectorXd eta = x.head(2), rate = x.tail(2);
        return 0.5 * rate.dot(rate) + 0.5 * eta.dot(K * eta); // unit generalized masses
    };
    HlmIntegrator hlm(equations, 0.05, x0, Eigen::Vector2d::Zero());
    const double initial = energy(x0);
    double worst = 0.0;
    for (int n = 0; n < 10000; ++n) {
        hlm.predict();
        hlm.correct(Eigen::Vector2d::Zero());
        worst = std::max(worst, std::abs(energy(hlm.state()) / initial - 1.0));
    }
    EXPECT_LT(worst, 1e-6);
}

TEST(HlmIntegrator, ExactIntegratorIsExactForLinearInput) {
    // x' = A x + B u with u linear in time: compare with a very fine HLM-free Taylor check,
    // the step of the exact integrator composed twice equals one step of double length.
    AeroelasticEquations equations(two_mode_model(0.1));
    const Eigen::Vector4d x0(0.1, 0.2, -0.3, 0.0);
    const Eigen::Vector2d u0(1.0, 0.0), u1(0.0, 2.0), um = 0.5 * (u0 + u1);
    const Eigen::VectorXd once =
        exact_step_linear_input(equations.A(), equations.B(), x0, u0, u1, 0.4);
    const Eigen::VectorXd half =
        exact_step_linear_input(equations.A(), equations.B(), x0, u0, um, 0.2);
    const Eigen::VectorXd twice =
        exact_step_linear_input(equations.A(), equations.B(), half, um, u1, 0.2);
    EXPECT_LT((once - twice).norm(), 1e-13);
    // With u = 0 it is the free response.
    const Eigen::VectorXd free = exact_step_linear_input(
        equations.A(), equations.B(), x0, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), 0.4);
    EXPECT_LT((free - exact_free_response(equations.A(), x0, 0.4)).norm(), 1e-14);
}

TEST(HlmIntegrator, CheckpointRestoreContinuesBitForBit) {
    AeroelasticEquations equations(two_mode_model(0.05));
    equations.set_motion(spin(0.8));
    const Eigen::Vector4d x0(0.3, -0.2, 0.1, 0.4);
    const double dt = 0.01;
    HlmIntegrator a(equations, dt, x0, force(x0, 0.0));
    auto step = [&](HlmIntegrator& hlm) {
        const Eigen::VectorXd predicted = hlm.predict();
        hlm.correct(force(predicted, hlm.time() + dt));
    };
    for (int n = 0; n < 50; ++n)
        step(a);
    const HlmIntegrator::Checkpoint saved = a.checkpoint();
    for (int n = 0; n < 50; ++n)
        step(a);
    HlmIntegrator b(equations, dt, Eigen::Vector4d::Zero(), Eigen::Vector2d::Zero());
    b.restore(saved);
    for (int n = 0; n < 50; ++n)
        step(b);
    EXPECT_EQ(a.state(), b.state());
    EXPECT_EQ(a.step(), 100);
    EXPECT_EQ(b.time(), a.time());
}

TEST(HlmIntegrator, TimeVaryingSpinFollowsTheMotion) {
    // Spin that ramps up: the integrator re-assembles A; compare with a 4x finer run
    // (second order: the difference shrinks about 4x per halving).
    AeroelasticEquations equations(two_mode_model(0.02));
    auto motion = [](double t) {
        AngularMotion m;
        m.omega_rad_per_s = Eigen::Vector3d(0.5 * t, 0, 0);
        m.omega_dot_rad_per_s2 = Eigen::Vector3d(0.5, 0, 0);
        return m;
    };
    const Eigen::Vector4d x0(1.0, 0.0, 0.0, 0.0);
    auto run = [&](int steps) {
        HlmIntegrator hlm(equations, 4.0 / steps, x0, Eigen::Vector2d::Zero(), 0.0, motion);
        for (int n = 0; n < steps; ++n) {
            hlm.predict();
            hlm.correct(Eigen::Vector2d::Zero());
        }
        return Eigen::VectorXd(hlm.state());
    };
    const Eigen::VectorXd reference = run(6400);
    const double coarse = (run(200) - reference).norm(), fine = (run(400) - reference).norm();
    EXPECT_GT(coarse / fine, 3.3);
    EXPECT_LT(coarse / fine, 4.7);
}
