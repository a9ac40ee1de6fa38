#include "flow/linear/anderson.hpp"

#include "core/error.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <string>

namespace spinflex {

AndersonAcceleration::AndersonAcceleration(int depth, std::vector<double> weight_pattern,
                                           SumOverRanks sum_over_ranks)
    : depth_(std::max(1, depth)), weight_pattern_(std::move(weight_pattern)),
      sum_over_ranks_(std::move(sum_over_ranks)),
      gram_(std::size_t(depth_) * std::size_t(depth_), 0.0) {
    if (weight_pattern_.empty()) weight_pattern_ = {1.0};
    for (double& w : weight_pattern_)
        w *= w; // the inner products weigh by the squares
}

void AndersonAcceleration::reset() {
    has_previous_ = false;
    differences_f_.clear();
    differences_g_.clear();
}

namespace {
std::vector<float> narrowed(const std::vector<double>& values) {
    return {values.begin(), values.end()};
}
} // namespace

std::vector<double> AndersonAcceleration::history_gram() const {
    std::vector<double> gram;
    const std::size_t m = differences_f_.size(), d = std::size_t(depth_);
    for (std::size_t i = 0; i < m; ++i)
        for (std::size_t j = 0; j < m; ++j)
            gram.push_back(gram_[i * d + j]);
    return gram;
}

// Through the in-place reads a checkpoint uses, so that both see one order.
AndersonHistory AndersonAcceleration::history() const {
    AndersonHistory history;
    const std::size_t n = previous_g_.size();
    for (int v = 0; v < history_vectors(); ++v) {
        std::vector<double>& vector = history.vectors.emplace_back(n);
        for (std::size_t e = 0; e < n; ++e)
            vector[e] = history_value(v, e);
    }
    history.gram = history_gram();
    return history;
}

void AndersonAcceleration::restore(AndersonHistory history) {
    reset();
    if (history.vectors.empty()) return;
    const std::size_t m = std::size_t(history.stored()), d = std::size_t(depth_);
    if (history.vectors.size() != 2 * m + 2 || m > d || history.gram.size() != m * m)
        throw Error("Anderson acceleration: a history of " +
                    std::to_string(history.vectors.size()) + " vectors and " +
                    std::to_string(history.gram.size()) + " Gram entries does not fit depth " +
                    std::to_string(depth_));
    previous_f_ = narrowed(history.vectors[0]);
    previous_g_ = std::move(history.vectors[1]);
    for (std::size_t i = 0; i < m; ++i) {
        differences_f_.push_back(narrowed(history.vectors[2 + 2 * i]));
        differences_g_.push_back(narrowed(history.vectors[3 + 2 * i]));
        for (std::size_t j = 0; j < m; ++j)
            gram_[i * d + j] = history.gram[i * m + j];
    }
    has_previous_ = true;
}

void AndersonAcceleration::accelerate(std::span<const double> x, std::vector<double>& mapped) {
    const std::size_t n = x.size(), period = weight_pattern_.size();
    if (n % period != 0 || mapped.size() != n)
        throw Error("Anderson acceleration: vectors of " + std::to_string(n) + " and " +
                    std::to_string(mapped.size()) + " entries for a weight pattern of " +
                    std::to_string(period));
    std::vector<double> f(n);
    for (std::size_t e = 0; e < n; ++e)
        f[e] = mapped[e] - x[e];
    if (has_previous_) {
        // Reuse the oldest difference's storage once the ring is full.
        std::vector<float> df, dg;
        if (int(differences_f_.size()) == depth_) {
            df = std::move(differences_f_.front()), dg = std::move(differences_g_.front());
            differences_f_.erase(differences_f_.begin());
            differences_g_.erase(differences_g_.begin());
            const std::size_t d = std::size_t(depth_);
            for (std::size_t i = 1; i < d; ++i) // the Gram matrix without row and column 0
                for (std::size_t j = 1; j < d; ++j)
                    gram_[(i - 1) * d + (j - 1)] = gram_[i * d + j];
        }
        df.resize(n), dg.resize(n);
        for (std::size_t e = 0; e < n; ++e) {
            df[e] = float(f[e] - double(previous_f_[e]));
            dg[e] = float(mapped[e] - previous_g_[e]);
        }
        differences_f_.push_back(std::move(df));
        differences_g_.push_back(std::move(dg));
    }
    previous_f_.resize(n);
    for (std::size_t e = 0; e < n; ++e)
        previous_f_[e] = float(f[e]);
    previous_g_ = mapped;
    has_previous_ = true;

    // One reduction: the newest difference against every stored one (the Gram matrix's new
    // row) and every stored one against f.
    const std::size_t m = differences_f_.size();
    if (m == 0) return;
    std::vector<double> sums(2 * m, 0.0);
    const std::vector<float>& newest = differences_f_.back();
    for (std::size_t i = 0; i < m; ++i) {
        const std::vector<float>& stored = differences_f_[i];
        double row = 0.0, against_f = 0.0;
        for (std::size_t block = 0; block < n; block += period)
            for (std::size_t k = 0; k < period; ++k) {
                const std::size_t e = block + k;
                const double w = weight_pattern_[k] * double(stored[e]);
                row += w * double(newest[e]);
                against_f += w * f[e];
            }
        sums[i] = row, sums[m + i] = against_f;
    }
    sum_over_ranks_(sums);
    const std::size_t d = std::size_t(depth_);
    for (std::size_t i = 0; i < m; ++i)
        gram_[(m - 1) * d + i] = gram_[i * d + (m - 1)] = sums[i];

    // The normal equations, scaled to a unit diagonal; a relative 1e-10 on the diagonal
    // keeps nearly parallel differences (a converged mode) from amplifying round-off.
    Eigen::MatrixXd normal(m, m);
    Eigen::VectorXd rhs(m), scale(m);
    for (std::size_t i = 0; i < m; ++i)
        scale(Eigen::Index(i)) = gram_[i * d + i] > 0.0 ? 1.0 / std::sqrt(gram_[i * d + i]) : 0.0;
    for (std::size_t i = 0; i < m; ++i) {
        const auto a = Eigen::Index(i);
        for (std::size_t j = 0; j < m; ++j)
            normal(a, Eigen::Index(j)) = gram_[i * d + j] * scale(a) * scale(Eigen::Index(j));
        normal(a, a) += 1e-10;
        rhs(a) = sums[m + i] * scale(a);
    }
    const Eigen::VectorXd gamma = normal.ldlt().solve(rhs).cwiseProduct(scale);
    if (!gamma.allFinite()) return; // G itself, as after a reset
    for (std::size_t i = 0; i < m; ++i) {
        const double g = gamma(Eigen::Index(i));
        const std::vector<float>& dg = differences_g_[i];
        for (std::size_t e = 0; e < n; ++e)
            mapped[e] -= g * double(dg[e]);
    }
}

} // namespace spinflex
