// Generalized aeroelastic equations of the spinning body: h_jk, J_j, J_jk, G~, K~,
// and the exact omega -+ Omega splitting of bending pairs under spin.
#include "core/constants.hpp"
#include "structure/beam_model.hpp"
#include "structure/natural_frequencies.hpp"
#include "structure/state_space.hpp"
#include "structure/structure_config.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace spinflex;

namespace {

ModalModel missile_modal() {
    return read_structure_config(std::string(SPINFLEX_SOURCE_DIR) + "/cases/missile/structure.yaml")
        .modal;
}

AngularMotion spin(double rate) {
    AngularMotion motion;
    motion.omega_rad_per_s = Eigen::Vector3d(rate, 0, 0);
    return motion;
}

} // namespace

TEST(SpinningTerms, HIsAntisymmetricAndGyroscopicCouplingOnlyWithinPairs) {
    AeroelasticEquations equations(missile_modal());
    const SpinningTerms& terms = equations.terms();
    const int n = terms.modes;
    double largest = 0.0;
    for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k)
            largest = std::max(largest, terms.h_of(j, k).norm());
    for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k)
            EXPECT_LT((terms.h_of(j, k) + terms.h_of(k, j)).norm(), 1e-15 * largest);
    equations.set_motion(spin(31.3));
    const Eigen::MatrixXd& G = equations.gyroscopic();
    EXPECT_LT((G + G.transpose()).cwiseAbs().maxCoeff(), 1e-13 * G.cwiseAbs().maxCoeff());
    for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k) {
            const bool pair = j / 2 == k / 2 && j != k;
            if (pair)
                EXPECT_GT(std::abs(G(j, k)), 1.0) << j << "," << k;
            else
                EXPECT_LT(std::abs(G(j, k)), 1e-10 * G.cwiseAbs().maxCoeff()) << j << "," << k;
        }
    // For mass-normalized pairs h_(2p-1)(2p) = M x_axis: G = -2 Omega.
    EXPECT_NEAR(G(0, 1), -2.0 * 31.3, 1e-9);
}

TEST(SpinningTerms, PairFrequenciesSplitExactlyIntoOmegaMinusAndPlusSpin) {
    AeroelasticEquations equations(missile_modal());
    const Eigen::VectorXd& omega = equations.model().frequencies_rad_per_s;
    for (double rate : {2.0, 31.3, 80.0}) {
        equations.set_motion(spin(rate));
        const auto frequencies = natural_frequencies(equations.A(), equations.modes());
        ASSERT_EQ(frequencies.size(), 8u);
        for (int p = 0; p < 4; ++p) {
            const double lower = (omega[2 * p] - rate) / (2 * constants::pi);
            const double upper = (omega[2 * p] + rate) / (2 * constants::pi);
            int found = 0;
            for (const NaturalFrequency& f : frequencies) {
                if (f.dominant_mode / 2 != p) continue;
                const double expected =
                    std::abs(f.frequency_hz - lower) < std::abs(f.frequency_hz - upper) ? lower
                                                                                        : upper;
                EXPECT_NEAR(f.frequency_hz / expected, 1.0, 1e-8)
                    << "pair " << p + 1 << " spin " << rate;
                EXPECT_LT(std::abs(f.damping_ratio), 1e-8);
                ++found;
            }
            EXPECT_EQ(found, 2) << "pair " << p + 1 << " spin " << rate;
        }
    }
}

TEST(SpinningTerms, MissileFirstPairAtThePaperSpinRate) {
    AeroelasticEquations equations(missile_modal());
    equations.set_motion(spin(31.3));
    const auto frequencies = natural_frequencies(equations.A(), equations.modes());
    EXPECT_NEAR(frequencies[0].frequency_hz, 14.95, 0.02);
    EXPECT_NEAR(frequencies[1].frequency_hz, 24.91, 0.02);
    EXPECT_EQ(frequencies[0].dominant_mode / 2, 0);
    EXPECT_EQ(frequencies[1].dominant_mode / 2, 0);
}

TEST(SpinningTerms, HandComputedTwoMassModel) {
    // Two unit masses at r = (+-1, 0, 0); mode 1 moves them along y, mode 2 along z.
    ModalModel model;
    model.name = "two masses";
    model.frequencies_rad_per_s = Eigen::Vector2d(10.0, 10.0);
    model.generalized_masses_kg = Eigen::Vector2d(2.0, 2.0);
    model.damping_ratios = Eigen::Vector2d::Zero();
    model.lumped.positions_m = {{1, 0, 0}, {-1, 0, 0}};
    model.lumped.masses_kg = {1.0, 1.0};
    model.lumped.shapes = {{{0, 1, 0}, {0, 1, 0}}, {{0, 0, 1}, {0, 0, 1}}};
    const SpinningTerms terms = compute_spinning_terms(model);
    EXPECT_TRUE(terms.h_of(0, 1).isApprox(Eigen::Vector3d(2, 0, 0)));
    EXPECT_TRUE(terms.h_of(1, 0).isApprox(Eigen::Vector3d(-2, 0, 0)));
    // J_1 = sum [2 (r.phi) E - (r phi^T + phi r^T)] dm: r.phi = 0, off-diagonal (x,y) terms cancel.
    EXPECT_LT(terms.J1[0].norm(), 1e-15);
    // J_11 = sum [2 E - 2 phi phi^T] dm = diag(4, 0, 4).
    EXPECT_TRUE(terms.J_of(0, 0).isApprox(Eigen::Vector3d(4, 0, 4).asDiagonal().toDenseMatrix()));
    AeroelasticEquations equations(model);
    AngularMotion motion;
    motion.omega_rad_per_s = Eigen::Vector3d(3.0, 0, 0);
    motion.omega_dot_rad_per_s2 = Eigen::Vector3d(0.5, 0, 0);
    equations.set_motion(motion);
    // K~_11 = K_11 - 1/2 omega^T J_11 omega = 200 - 0.5 * 9 * 4; K~_12 = -omega_dot . h_12 = -1.
    EXPECT_NEAR(equations.stiffness()(0, 0), 200.0 - 18.0, 1e-12);
    EXPECT_NEAR(equations.stiffness()(0, 1), -0.5 * 2.0, 1e-12);
    EXPECT_NEAR(equations.stiffness()(1, 0), +0.5 * 2.0, 1e-12);
    EXPECT_NEAR(equations.gyroscopic()(0, 1), -2.0 * 3.0 * 2.0, 1e-12);
    // One mass at r = (0, 0, 1) moving radially (phi = e_z): spinning at Omega about x,
    // its centrifugal force m Omega^2 r along phi is 1/2 omega^T J_1 omega = Omega^2.
    ModalModel radial;
    radial.name = "radial mass";
    radial.frequencies_rad_per_s = Eigen::VectorXd::Constant(1, 5.0);
    radial.generalized_masses_kg = Eigen::VectorXd::Constant(1, 1.0);
    radial.damping_ratios = Eigen::VectorXd::Zero(1);
    radial.lumped.positions_m = {{0, 0, 1}};
    radial.lumped.masses_kg = {1.0};
    radial.lumped.shapes = {{{0, 0, 1}}};
    AeroelasticEquations spinning(radial);
    spinning.set_motion(spin(3.0));
    EXPECT_NEAR(spinning.centrifugal_force()[0], 9.0, 1e-12);
    // ... and the centrifugal softening -1/2 omega^T J_11 omega = -Omega^2 (J_11 = diag(2, 2, 0)).
    EXPECT_NEAR(spinning.stiffness()(0, 0), 25.0 - 9.0, 1e-12);
}

TEST(SpinningTerms, CentrifugalForceOfFreeFreeBeamModesVanishes) {
    // r_i on the axis and mean axes (sum dm r x phi = 0) make 1/2 omega^T J_j omega = 0.
    AeroelasticEquations equations(missile_modal());
    AngularMotion motion;
    motion.omega_rad_per_s = Eigen::Vector3d(31.3, 0.7, -0.4);
    equations.set_motion(motion);
    EXPECT_LT(equations.centrifugal_force().cwiseAbs().maxCoeff(), 1e-10);
}

TEST(SpinningTerms, ModelWithoutLumpedMassesRefusesSpin) {
    ModalModel model;
    model.name = "no masses";
    model.frequencies_rad_per_s = Eigen::Vector2d(1, 2);
    model.generalized_masses_kg = Eigen::Vector2d(1, 1);
    model.damping_ratios = Eigen::Vector2d::Zero();
    AeroelasticEquations equations(model);
    EXPECT_THROW(equations.set_motion(spin(1.0)), std::exception);
}
