// Right-preconditioned GMRES (Saad & Schultz 1986) on distributed vectors, for the
// Newton-Krylov pseudo-time solver: the operator applies A M^-1 to a vector, the inner
// product sums over all ranks (given by the caller, so this file needs no MPI), and the
// Arnoldi basis is orthogonalised by modified Gram-Schmidt. No restart: the caller
// bounds the iterations (one Newton step), and the result is the combination of the
// basis vectors that minimises the residual; the caller applies M^-1 to it once.
#pragma once

#include <functional>
#include <vector>

namespace spinflex {

struct GmresSettings {
    int max_iterations = 20;
    double relative_tolerance = 1e-2; // stop when |b - A M^-1 y| <= tol |b|
};

struct GmresResult {
    std::vector<double> solution; // y: the solution of A M^-1 y = b (apply M^-1 for x)
    int iterations = 0;
    double relative_residual = 1.0;
};

using LinearOperator = std::function<void(const std::vector<double>& in, std::vector<double>& out)>;
using InnerProduct = std::function<double(const std::vector<double>&, const std::vector<double>&)>;

// The Krylov basis, kept by a caller that solves many systems of one size: its vectors
// are allocated (and their pages touched) once, not at every iteration. `apply` writes
// every entry of its output, so the basis is never zero-filled.
struct GmresWorkspace {
    std::vector<std::vector<double>> basis;
};

// Solves (A M^-1) y = b; `apply` is A M^-1. Collective when `inner` is.
GmresResult gmres(const LinearOperator& apply, const InnerProduct& inner,
                  const std::vector<double>& b, const GmresSettings& settings,
                  GmresWorkspace& workspace);
GmresResult gmres(const LinearOperator& apply, const InnerProduct& inner,
                  const std::vector<double>& b, const GmresSettings& settings);

} // namespace spinflex
