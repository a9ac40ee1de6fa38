// Anderson acceleration (Anderson 1965; Walker & Ni 2011, "type II", no damping) of a
// fixed-point iteration x -> G(x) on distributed vectors: the next iterate is G(x_k) minus
// the combination of the last `depth` differences of G that best cancels the newest
// residual f_k = G(x_k) - x_k in the least-squares sense,
//   gamma = argmin | f_k - sum_i gamma_i (f_(i+1) - f_i) |,
//   x_(k+1) = G(x_k) - sum_i gamma_i (G_(i+1) - G_i).
// On a linear map it is GMRES's minimisation spread over the iterations; on the steady
// solver's defect correction it extrapolates the slow modes the first-order operator
// leaves. Weighted inner products (a weight pattern repeated along the vector, e.g. the
// scales of a cell's unknowns) over the caller's entries; the reductions over the ranks go
// through `sum_over_ranks` (so this file needs no MPI). The differences and the last f are
// kept in single precision (a relative 6e-8 of each: far below what the least squares and
// the combination need), the last G - the full iterate, whose differences they are - in
// double: the history costs 4 (2 depth + 1) + 8 bytes per entry.
#pragma once

#include <functional>
#include <span>
#include <vector>

namespace spinflex {

using SumOverRanks = std::function<void(std::span<double> values)>;

// What the iteration remembers, for a checkpoint: the last residual f and map value G
// (vectors[0], vectors[1]), then the stored differences (f, G) pairs oldest first (all but
// G single-precision values, exact in double), and the Gram matrix of the f differences
// (stored x stored, row-major). Empty: no history.
struct AndersonHistory {
    std::vector<std::vector<double>> vectors;
    std::vector<double> gram;
    int stored() const { return vectors.empty() ? 0 : int(vectors.size() - 2) / 2; }
};

class AndersonAcceleration {
  public:
    // depth >= 1 differences kept; weight_pattern[e % its size] scales entry e in every inner
    // product.
    AndersonAcceleration(int depth, std::vector<double> weight_pattern,
                         SumOverRanks sum_over_ranks);

    // x: the iterate the map started from; mapped: G(x), overwritten by the next iterate.
    // The first call after a reset (or construction) leaves `mapped` as it is. Collective.
    void accelerate(std::span<const double> x, std::vector<double>& mapped);
    // Forget the history (the map changed, or an accelerated iterate was refused).
    void reset();
    int stored() const { return int(differences_f_.size()); }
    AndersonHistory history() const;
    // The history read in place (a checkpoint packs it without a copy of its own): the
    // number of its vectors, entry e of vector v (the order of AndersonHistory::vectors) and
    // its Gram matrix.
    int history_vectors() const { return has_previous_ ? 2 + 2 * stored() : 0; }
    double history_value(int v, std::size_t e) const {
        if (v == 0) return previous_f_[e];
        if (v == 1) return previous_g_[e];
        const std::size_t pair = std::size_t(v - 2) / 2;
        return v % 2 == 0 ? differences_f_[pair][e] : differences_g_[pair][e];
    }
    std::vector<double> history_gram() const;
    // The history of another instance of the same depth and size (a restart).
    void restore(AndersonHistory history);

  private:
    int depth_;
    std::vector<double> weight_pattern_;
    SumOverRanks sum_over_ranks_;
    std::vector<float> previous_f_;
    std::vector<double> previous_g_;
    bool has_previous_ = false;
    // Ring of the last differences of f and G, oldest first, and the Gram matrix of the f
    // differences (row-major, depth x depth), kept up to date one row per call.
    std::vector<std::vector<float>> differences_f_, differences_g_;
    std::vector<double> gram_;
};

} // namespace spinflex
