#include "structure/exact_integrator.hpp"

#include <unsupported/Eigen/MatrixFunctions>

namespace spinflex {

Eigen::VectorXd exact_step_linear_input(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                        const Eigen::VectorXd& x0, const Eigen::VectorXd& u0,
                                        const Eigen::VectorXd& u1, double dt) {
    const int n = int(A.rows());
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n + 2, n + 2);
    M.topLeftCorner(n, n) = A;
    M.block(0, n, n, 1) = B * (u1 - u0);
    M.block(0, n + 1, n, 1) = B * u0;
    M(n, n + 1) = 1.0 / dt;
    Eigen::VectorXd z = Eigen::VectorXd::Zero(n + 2);
    z.head(n) = x0;
    z[n + 1] = 1.0;
    const Eigen::MatrixXd propagator = (M * dt).exp();
    return (propagator * z).head(n);
}

Eigen::VectorXd exact_free_response(const Eigen::MatrixXd& A, const Eigen::VectorXd& x0, double t) {
    return (A * t).exp() * x0;
}

} // namespace spinflex
