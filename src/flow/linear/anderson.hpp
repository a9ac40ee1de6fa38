// Anderson acceleration (Anderson 1965; Walker & Ni 2011, "type II", no damping) of a
// fixed-point iteration x -> G(x) on distributed vectors: the next iterate is G(x_k) minus
// the combination of the last `depth` differences of G that best cancels the newest
// residual f_k = G(x_k) - x_k in the least-squares sense,
//   gamma = argmin |f_k - sum_i gamma_i (f_i+1 - f_i)|,  x_k+1 = G(x_k) - sum_i gamma_i (G_i+1 -
//   G_i).
// On a linear map it is GMRES's minimisation spread over the iterations; on the steady
// solver's defect correction it extrapolates the slow modes the first-order operator
// leaves. Weighted inner products (the caller's scales) over the caller's entries; the
// reductions over the ranks go through `sum_over_ranks` (so this file needs no MPI).
#pragma once

#include <functional>
#include <span>
#include <vector>

namespace spinflex {

using SumOverRanks = std::function<void(std::span<double> values)>;

// What the iteration remembers, for a checkpoint: the last residual f and map value G
// (vectors[0], vectors[1]), then the stored differences (f, G) pairs oldest first, and the
// Gram matrix of the f differences (stored x stored, row-major). Empty: no history.
struct AndersonHistory {
    std::vector<std::vector<double>> vectors;
    std::vector<double> gram;
    int stored() const { return vectors.empty() ? 0 : int(vectors.size() - 2) / 2; }
};

class AndersonAcceleration {
  public:
    // depth >= 1 differences kept; weight[e] scales entry e in every inner product.
    AndersonAcceleration(int depth, std::vector<double> weight, SumOverRanks sum_over_ranks);

    // x: the iterate the map started from; mapped: G(x), overwritten by the next iterate.
    // The first call after a reset (or construction) leaves `mapped` as it is. Collective.
    void accelerate(std::span<const double> x, std::vector<double>& mapped);
    // Forget the history (the map changed, or an accelerated iterate was refused).
    void reset();
    int stored() const { return int(differences_f_.size()); }
    AndersonHistory history() const;
    // The history of another instance of the same depth and size (a restart).
    void restore(AndersonHistory history);

  private:
    int depth_;
    std::vector<double> weight_;
    SumOverRanks sum_over_ranks_;
    std::vector<double> previous_f_, previous_g_;
    bool has_previous_ = false;
    // Ring of the last differences of f and G, oldest first, and the Gram matrix of the f
    // differences (row-major, depth x depth), kept up to date one row per call.
    std::vector<std::vector<double>> differences_f_, differences_g_;
    std::vector<double> gram_;
};

} // namespace spinflex
