// GMRES: exact in as many iterations as the operator has distinct eigenvalues (the
// minimal polynomial), the minimal-residual property (the residual never grows), the
// tolerance stop, and right preconditioning.
#include "flow/linear/gmres.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <random>

using namespace spinflex;

namespace {

double dot_product(const std::vector<double>& a, const std::vector<double>& b) {
    double s = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i)
        s += a[i] * b[i];
    return s;
}

LinearOperator matrix_operator(const Eigen::MatrixXd& A) {
    return [A](const std::vector<double>& in, std::vector<double>& out) {
        const Eigen::VectorXd y = A * Eigen::Map<const Eigen::VectorXd>(in.data(), in.size());
        out.assign(y.data(), y.data() + y.size());
    };
}

double residual_of(const Eigen::MatrixXd& A, const std::vector<double>& y,
                   const Eigen::VectorXd& b) {
    return (b - A * Eigen::Map<const Eigen::VectorXd>(y.data(), y.size())).norm() / b.norm();
}

// Draws of one distribution g (it keeps the second value of each pair it makes, so a test
// draws all its numbers through one g): diagonal I + scale G, G standard normal, row by row.
using Normal = std::normal_distribution<double>;
Eigen::MatrixXd normal_matrix(std::mt19937& random, Normal& g, int n, double diagonal,
                              double scale) {
    Eigen::MatrixXd M(n, n);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            M(i, j) = (i == j ? diagonal : 0.0) + scale * g(random);
    return M;
}

Eigen::VectorXd normal_vector(std::mt19937& random, Normal& g, int n) {
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i)
        v[i] = g(random);
    return v;
}

} // namespace

TEST(Gmres, ExactAfterAsManyIterationsAsDistinctEigenvalues) {
    // A = V diag(1, 2, 5) V^-1 (non-normal, 40 x 40): its minimal polynomial has degree 3.
    std::mt19937 random(3);
    Normal g;
    const int n = 40;
    const Eigen::MatrixXd V = normal_matrix(random, g, n, 3.0, 0.3);
    Eigen::VectorXd eigenvalues(n);
    for (int i = 0; i < n; ++i)
        eigenvalues[i] = i % 3 == 0 ? 1.0 : i % 3 == 1 ? 2.0 : 5.0;
    const Eigen::MatrixXd A = V * eigenvalues.asDiagonal() * V.inverse();
    const Eigen::VectorXd b = normal_vector(random, g, n);
    const std::vector<double> rhs(b.data(), b.data() + n);
    const GmresResult result = gmres(matrix_operator(A), dot_product, rhs, {10, 1e-10});
    EXPECT_EQ(result.iterations, 3);
    EXPECT_LT(residual_of(A, result.solution, b), 1e-9);
    EXPECT_NEAR(result.relative_residual, residual_of(A, result.solution, b), 1e-9);
}

TEST(Gmres, ResidualNeverGrowsAndTheToleranceStops) {
    std::mt19937 random(5);
    std::normal_distribution<double> g;
    const int n = 60;
    Eigen::MatrixXd A = Eigen::MatrixXd::Identity(n, n) * 4.0;
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j)
            A(i, j) += 0.25 * g(random); // eigenvalues spread in a disc about 4
    Eigen::VectorXd b(n);
    for (int i = 0; i < n; ++i)
        b[i] = g(random);
    const std::vector<double> rhs(b.data(), b.data() + n);
    double previous = 1.0;
    for (int m = 1; m <= 12; ++m) {
        const GmresResult r = gmres(matrix_operator(A), dot_product, rhs, {m, 1e-14});
        const double actual = residual_of(A, r.solution, b);
        EXPECT_LE(actual, previous * (1.0 + 1e-12)) << m; // Krylov spaces are nested
        EXPECT_NEAR(r.relative_residual, actual, 1e-10) << m;
        previous = actual;
    }
    const GmresResult stopped = gmres(matrix_operator(A), dot_product, rhs, {60, 1e-3});
    EXPECT_LE(stopped.relative_residual, 1e-3);
    EXPECT_LT(stopped.iterations, 60);
    const GmresResult before =
        gmres(matrix_operator(A), dot_product, rhs, {stopped.iterations - 1, 0.0});
    EXPECT_GT(before.relative_residual,
              1e-3); // it stopped at the first iterate below the tolerance
}

TEST(Gmres, RightPreconditioningSolvesTheOriginalSystem) {
    // Columns scaled over 5 orders (unknowns of very different size, like density and
    // energy) with the column scaling as preconditioner: the result y of (A M^-1) y = b
    // gives x = M^-1 y with A x = b.
    const int n = 30;
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n, n);
    for (int j = 0; j < n; ++j) {
        const double scale = std::pow(10.0, j % 6);
        A(j, j) = scale;
        if (j > 0) A(j - 1, j) = 0.2 * scale;
        if (j + 1 < n) A(j + 1, j) = 0.3 * scale;
    }
    const Eigen::VectorXd inverse_diagonal = A.diagonal().cwiseInverse();
    const Eigen::MatrixXd preconditioned = A * inverse_diagonal.asDiagonal();
    Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, 1.0, 2.0);
    const std::vector<double> rhs(b.data(), b.data() + n);
    const GmresResult r = gmres(matrix_operator(preconditioned), dot_product, rhs, {30, 1e-12});
    Eigen::VectorXd x =
        inverse_diagonal.cwiseProduct(Eigen::Map<const Eigen::VectorXd>(r.solution.data(), n));
    EXPECT_LT((A * x - b).norm() / b.norm(), 1e-10);
    EXPECT_LT(r.iterations, 30);
    const GmresResult plain = gmres(matrix_operator(A), dot_product, rhs, {r.iterations, 0.0});
    EXPECT_GT(plain.relative_residual, 1e3 * r.relative_residual); // what the scaling buys
}

TEST(Gmres, AKeptWorkspaceGivesTheBitsOfAFreshSolveForAnySystem) {
    // One workspace through systems of other sizes and iteration counts (the Newton
    // steps of a run reuse it): every solve is bit for bit the solve with a fresh basis.
    std::mt19937 random(11);
    std::normal_distribution<double> g;
    GmresWorkspace workspace;
    for (const auto& [n, iterations] : {std::pair{30, 12}, std::pair{50, 25}, std::pair{20, 8}}) {
        Eigen::MatrixXd A = Eigen::MatrixXd::Identity(n, n) * 4.0;
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j)
                A(i, j) += 0.5 * g(random);
        std::vector<double> rhs(n);
        for (double& v : rhs)
            v = g(random);
        const GmresResult fresh = gmres(matrix_operator(A), dot_product, rhs, {iterations, 1e-12});
        const GmresResult kept =
            gmres(matrix_operator(A), dot_product, rhs, {iterations, 1e-12}, workspace);
        EXPECT_EQ(kept.iterations, fresh.iterations);
        EXPECT_EQ(kept.solution, fresh.solution);
        EXPECT_EQ(kept.relative_residual, fresh.relative_residual);
    }
}

TEST(Gmres, TheResidualEstimateStaysTrueOnAnIllConditionedOperator) {
    // A normal matrix with eigenvalues over 8 orders (Q diag Q^T, Q orthogonal): the
    // Krylov vectors become nearly dependent and each new vector loses most of its length
    // to the projection. An orthogonalisation that loses the basis's orthogonality there
    // (classical Gram-Schmidt in one pass: the Givens estimate then drifts from the true
    // residual, 0.023 against 0.027 after 70 iterations) fails this; modified Gram-Schmidt
    // keeps the two equal to round-off.
    std::mt19937 random(17);
    Normal g;
    const int n = 80;
    const Eigen::MatrixXd Q =
        Eigen::HouseholderQR<Eigen::MatrixXd>(normal_matrix(random, g, n, 0.0, 1.0)).householderQ();
    Eigen::VectorXd eigenvalues(n);
    for (int i = 0; i < n; ++i)
        eigenvalues[i] = std::pow(10.0, 8.0 * i / (n - 1));
    const Eigen::MatrixXd A = Q * eigenvalues.asDiagonal() * Q.transpose();
    const Eigen::VectorXd b = normal_vector(random, g, n);
    const std::vector<double> rhs(b.data(), b.data() + n);
    const GmresResult r = gmres(matrix_operator(A), dot_product, rhs, {70, 0.0});
    const double actual = residual_of(A, r.solution, b);
    EXPECT_NEAR(r.relative_residual, actual, 1e-8 + 1e-6 * actual) << r.iterations;
}
