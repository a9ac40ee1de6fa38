#include "structure/state_space.hpp"

#include "core/error.hpp"

namespace spinflex {

AeroelasticEquations::AeroelasticEquations(ModalModel model) : model_(std::move(model)) {
    model_.check();
    terms_ = compute_spinning_terms(model_);
    assemble();
}

void AeroelasticEquations::set_motion(const AngularMotion& motion) {
    if (motion == motion_) return;
    const bool rotating = motion.omega_rad_per_s.squaredNorm() > 0.0 ||
                          motion.omega_dot_rad_per_s2.squaredNorm() > 0.0;
    if (rotating && model_.lumped.count() == 0)
        throw Error(
            "modal model '" + model_.name +
            "' has no lumped masses: the spinning-body terms (h_jk, J_j, J_jk) cannot be formed");
    motion_ = motion;
    assemble();
}

void AeroelasticEquations::assemble() {
    const int n = modes();
    const Eigen::Vector3d& w = motion_.omega_rad_per_s;
    const Eigen::Vector3d& w_dot = motion_.omega_dot_rad_per_s2;
    G_ = model_.damping();
    K_ = model_.stiffness();
    q_ = Eigen::VectorXd::Zero(n);
    for (int j = 0; j < n; ++j) {
        q_[j] = 0.5 * w.dot(terms_.J1[j] * w);
        for (int k = 0; k < n; ++k) {
            G_(j, k) += -2.0 * w.dot(terms_.h_of(j, k));
            K_(j, k) += -w_dot.dot(terms_.h_of(j, k)) - 0.5 * w.dot(terms_.J_of(j, k) * w);
        }
    }
    const Eigen::VectorXd inverse_mass = model_.generalized_masses_kg.cwiseInverse();
    A_ = Eigen::MatrixXd::Zero(2 * n, 2 * n);
    A_.topRightCorner(n, n) = Eigen::MatrixXd::Identity(n, n);
    A_.bottomLeftCorner(n, n) = -(inverse_mass.asDiagonal() * K_);
    A_.bottomRightCorner(n, n) = -(inverse_mass.asDiagonal() * G_);
    B_ = Eigen::MatrixXd::Zero(2 * n, n);
    B_.bottomRows(n) = inverse_mass.asDiagonal();
}

Eigen::VectorXd AeroelasticEquations::rate(const Eigen::VectorXd& x,
                                           const Eigen::VectorXd& Q) const {
    return A_ * x + B_ * (Q + q_);
}

} // namespace spinflex
