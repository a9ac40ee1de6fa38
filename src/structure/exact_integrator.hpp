// Exact reference integration of x' = A x + B u(t) for the tests: over one step with u
// linear in time (u0 at the start, u1 at the end) the solution is exp(M dt) applied to
// the augmented state [x; s; 1], M = [[A, B (u1 - u0), B u0], [0, 0, 1/dt], [0, 0, 0]].
#pragma once

#include <Eigen/Dense>

namespace spinflex {

Eigen::VectorXd exact_step_linear_input(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B,
                                        const Eigen::VectorXd& x0, const Eigen::VectorXd& u0,
                                        const Eigen::VectorXd& u1, double dt);
// exp(A t) x0.
Eigen::VectorXd exact_free_response(const Eigen::MatrixXd& A, const Eigen::VectorXd& x0, double t);

} // namespace spinflex
