#include "flow/linear/gmres.hpp"

#include <cmath>

namespace spinflex {

GmresResult gmres(const LinearOperator& apply, const InnerProduct& inner,
                  const std::vector<double>& b, const GmresSettings& settings) {
    GmresWorkspace workspace;
    return gmres(apply, inner, b, settings, workspace);
}

GmresResult gmres(const LinearOperator& apply, const InnerProduct& inner,
                  const std::vector<double>& b, const GmresSettings& settings,
                  GmresWorkspace& workspace) {
    const std::size_t n = b.size();
    const int m = std::max(1, settings.max_iterations);
    GmresResult result;
    result.solution.assign(n, 0.0);
    const double beta = std::sqrt(inner(b, b));
    if (beta == 0.0) {
        result.relative_residual = 0.0;
        return result;
    }
    std::vector<std::vector<double>>& basis = workspace.basis;
    if (basis.size() < std::size_t(m) + 1) basis.resize(std::size_t(m) + 1);
    basis[0].resize(n);
    for (std::size_t e = 0; e < n; ++e)
        basis[0][e] = b[e] / beta;
    // Hessenberg matrix column by column, reduced to triangular by Givens rotations.
    std::vector<std::vector<double>> h;
    std::vector<double> cosines, sines, g{beta};
    int k = 0;
    for (; k < m; ++k) {
        std::vector<double>& w = basis[std::size_t(k) + 1];
        apply(basis[k], w);
        std::vector<double> column(k + 2, 0.0);
        for (int i = 0; i <= k; ++i) {
            column[i] = inner(w, basis[i]);
            for (std::size_t e = 0; e < n; ++e)
                w[e] -= column[i] * basis[i][e];
        }
        column[k + 1] = std::sqrt(inner(w, w));
        for (int i = 0; i < k; ++i) { // earlier rotations
            const double a = column[i], c = column[i + 1];
            column[i] = cosines[i] * a + sines[i] * c;
            column[i + 1] = -sines[i] * a + cosines[i] * c;
        }
        const double radius = std::hypot(column[k], column[k + 1]);
        const double cs = radius > 0.0 ? column[k] / radius : 1.0;
        const double sn = radius > 0.0 ? column[k + 1] / radius : 0.0;
        cosines.push_back(cs), sines.push_back(sn);
        const double next_norm = column[k + 1];
        column[k] = radius, column[k + 1] = 0.0;
        g.push_back(-sn * g[k]);
        g[k] *= cs;
        h.push_back(std::move(column));
        result.relative_residual = std::abs(g[k + 1]) / beta;
        if (result.relative_residual <= settings.relative_tolerance || next_norm == 0.0 ||
            k + 1 == m) {
            ++k;
            break;
        }
        for (double& v : w)
            v /= next_norm;
    }
    result.iterations = k;
    // Back substitution of the k x k triangle, then y = sum of basis vectors.
    std::vector<double> coefficients(k, 0.0);
    for (int i = k - 1; i >= 0; --i) {
        double s = g[i];
        for (int j = i + 1; j < k; ++j)
            s -= h[j][i] * coefficients[j];
        coefficients[i] = h[i][i] != 0.0 ? s / h[i][i] : 0.0;
    }
    for (int i = 0; i < k; ++i)
        for (std::size_t e = 0; e < n; ++e)
            result.solution[e] += coefficients[i] * basis[i][e];
    return result;
}

} // namespace spinflex
