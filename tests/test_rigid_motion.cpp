// Rigid motion: rotation sequence, angular velocity from Euler-angle rates, prescribed
// spin, pitch/plunge and general attitude motions against finite differences.
#include "core/constants.hpp"
#include "motion/rigid_motion.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace spinflex;

namespace {
// Body-frame angular velocity from T^T dT/dt by central differences.
Eigen::Vector3d numerical_body_rate(const RigidMotion& motion, double t) {
    const double h = 1e-6;
    const Eigen::Matrix3d T = body_to_inertial(motion(t).attitude);
    const Eigen::Matrix3d dT =
        (body_to_inertial(motion(t + h).attitude) - body_to_inertial(motion(t - h).attitude)) /
        (2 * h);
    const Eigen::Matrix3d W = T.transpose() * dT; // skew matrix [omega]x
    return {W(2, 1), W(0, 2), W(1, 0)};
}
} // namespace

TEST(RigidMotion, ZYXSequence) {
    // Yaw alone turns x towards y; pitch alone turns x towards -z; roll alone turns y towards z.
    EXPECT_TRUE((body_to_inertial({0, 0, constants::pi / 2}) * Eigen::Vector3d::UnitX())
                    .isApprox(Eigen::Vector3d::UnitY()));
    EXPECT_TRUE((body_to_inertial({0, constants::pi / 2, 0}) * Eigen::Vector3d::UnitX())
                    .isApprox(-Eigen::Vector3d::UnitZ()));
    EXPECT_TRUE((body_to_inertial({constants::pi / 2, 0, 0}) * Eigen::Vector3d::UnitY())
                    .isApprox(Eigen::Vector3d::UnitZ()));
    const Attitude a{0.3, -0.2, 0.7};
    const Eigen::Matrix3d T = body_to_inertial(a);
    EXPECT_TRUE((T.transpose() * T).isApprox(Eigen::Matrix3d::Identity(), 1e-14));
    EXPECT_NEAR(T.determinant(), 1.0, 1e-14);
}

TEST(RigidMotion, AngularVelocityMatchesTheRotationOfEveryPrescribedMotion) {
    const RigidMotion spin = constant_spin(31.3, {0.1, 0.036, -0.2});
    const RigidMotion pitching = pitch_plunge(0.02, 0.05, 0.01, 3.0, 0.4);
    const RigidMotion general = general_attitude([](double t) {
        return Attitude{2.0 * t + 0.1 * std::sin(5 * t), 0.3 * std::sin(2 * t),
                        0.2 * std::cos(3 * t)};
    });
    for (const RigidMotion* motion : {&spin, &pitching, &general})
        for (double t : {0.0, 0.013, 0.4}) {
            const RigidState state = (*motion)(t);
            const Eigen::Vector3d analytic = body_angular_velocity(state.attitude, state.rates);
            EXPECT_LT((analytic - numerical_body_rate(*motion, t)).norm(),
                      1e-5 * (1 + analytic.norm()))
                << t;
        }
    EXPECT_TRUE(body_angular_velocity(spin(0.5).attitude, spin(0.5).rates)
                    .isApprox(Eigen::Vector3d(31.3, 0, 0)));
    // Plunge velocity is the derivative of the plunge.
    const double h = 1e-6;
    EXPECT_NEAR(pitching(0.2).cg_velocity_m_per_s.z(),
                (pitching(0.2 + h).cg_offset_m.z() - pitching(0.2 - h).cg_offset_m.z()) / (2 * h),
                1e-6);
}

TEST(RigidMotion, PositionsRotateAboutTheCentreOfMass) {
    const Vec3 cg{2.0, 0.0, 0.0};
    const Eigen::Matrix3d T = body_to_inertial({0.4, 0.0, 0.0});
    const Vec3 on_axis = rigid_position(T, {3.0, 0.0, 0.0}, cg, Eigen::Vector3d::Zero());
    EXPECT_NEAR(norm(on_axis - Vec3{3.0, 0.0, 0.0}), 0.0, 1e-15); // roll keeps the axis
    const Vec3 moved = rigid_position(T, {2.0, 1.0, 0.0}, cg, Eigen::Vector3d(0, 0, 0.5));
    EXPECT_NEAR(moved.y, std::cos(0.4), 1e-15);
    EXPECT_NEAR(moved.z, std::sin(0.4) + 0.5, 1e-15);
}
