// Generalized dynamic aeroelastic equations of the spinning flexible body and their
// state-space form. With body-frame angular velocity omega and acceleration omega_dot:
//   M eta'' + G~ eta' + K~ eta = Q~,
//   G~_jk = -2 omega . h_jk (+ modal damping 2 zeta_j omega_j M_jj on the diagonal),
//   K~_jk = K_jk - omega_dot . h_jk - 1/2 omega^T J_jk omega,
//   Q~_j  = Q_j + 1/2 omega^T J_j omega.
// State x = [eta; eta'], x' = A x + B (Q + q_c), A = [[0, I], [-M^-1 K~, -M^-1 G~]],
// B = [0; M^-1], q_c the centrifugal generalized force. No spin is omega = 0 of the
// same code.
#pragma once

#include "structure/modal_model.hpp"
#include "structure/spinning_terms.hpp"

#include <Eigen/Dense>

namespace spinflex {

struct AngularMotion {
    Eigen::Vector3d omega_rad_per_s = Eigen::Vector3d::Zero();      // body frame
    Eigen::Vector3d omega_dot_rad_per_s2 = Eigen::Vector3d::Zero(); // body frame
    bool operator==(const AngularMotion&) const = default;
};

class AeroelasticEquations {
  public:
    explicit AeroelasticEquations(ModalModel model);
    void set_motion(const AngularMotion& motion); // re-assembles when it changes
    const AngularMotion& motion() const { return motion_; }

    int modes() const { return model_.mode_count(); }
    int states() const { return 2 * modes(); }
    const ModalModel& model() const { return model_; }
    const SpinningTerms& terms() const { return terms_; }
    const Eigen::MatrixXd& gyroscopic() const { return G_; } // G~ (with modal damping)
    const Eigen::MatrixXd& stiffness() const { return K_; }  // K~
    const Eigen::VectorXd& centrifugal_force() const { return q_; }
    const Eigen::MatrixXd& A() const { return A_; }
    const Eigen::MatrixXd& B() const { return B_; }
    // x' for state x and generalized aerodynamic force Q.
    Eigen::VectorXd rate(const Eigen::VectorXd& x, const Eigen::VectorXd& Q) const;

  private:
    void assemble();
    ModalModel model_;
    SpinningTerms terms_;
    AngularMotion motion_;
    Eigen::MatrixXd G_, K_, A_, B_;
    Eigen::VectorXd q_;
};

} // namespace spinflex
