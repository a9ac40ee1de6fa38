// Anderson acceleration: on an affine map in n dimensions with at least n differences kept
// it finds the fixed point in n + 1 steps (it is GMRES's minimisation then, Walker & Ni
// 2011); with a short memory it still beats the plain iteration by far on a slow
// contraction; a history written out and read back continues bit for bit; the weights
// enter the least-squares problem, and a repeated pattern of them is the whole vector's.
#include "flow/linear/anderson.hpp"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <utility>

using namespace spinflex;

namespace {

// A non-symmetric affine contraction x -> M x + c with spectral radius `radius`:
// M = S diag(lambda) S^-1, lambda uniform in [-radius, radius], S = I + 0.3 G.
struct AffineMap {
    Eigen::MatrixXd M;
    Eigen::VectorXd c, fixed_point;

    AffineMap(int n, double radius, unsigned seed) {
        std::mt19937 random(seed);
        std::normal_distribution<double> g;
        std::uniform_real_distribution<double> u(-radius, radius);
        Eigen::MatrixXd S = Eigen::MatrixXd::Identity(n, n);
        Eigen::VectorXd lambda(n);
        c.resize(n);
        for (int i = 0; i < n; ++i) {
            for (int j = 0; j < n; ++j)
                S(i, j) += 0.3 * g(random) / std::sqrt(double(n));
            lambda(i) = u(random);
            c(i) = g(random);
        }
        lambda(0) = radius; // the slow mode present
        M = S * lambda.asDiagonal() * S.inverse();
        fixed_point = (Eigen::MatrixXd::Identity(n, n) - M).partialPivLu().solve(c);
    }
    std::vector<double> operator()(const std::vector<double>& x) const {
        const Eigen::VectorXd y = M * Eigen::Map<const Eigen::VectorXd>(x.data(), x.size()) + c;
        return {y.data(), y.data() + y.size()};
    }
    double error(const std::vector<double>& x) const {
        return (Eigen::Map<const Eigen::VectorXd>(x.data(), x.size()) - fixed_point).norm() /
               fixed_point.norm();
    }
};

SumOverRanks one_rank() {
    return [](std::span<double>) {};
}

// Iterations of x <- accelerate(x, G(x)) until the error is below `tolerance` (at most
// `limit`); depth 0: the plain iteration x <- G(x).
int iterations_to(const AffineMap& map, int depth, double tolerance, int limit) {
    const std::size_t n = std::size_t(map.c.size());
    AndersonAcceleration anderson(std::max(depth, 1), std::vector<double>(n, 1.0), one_rank());
    std::vector<double> x(n, 0.0);
    for (int k = 1; k <= limit; ++k) {
        std::vector<double> next = map(x);
        if (depth > 0) anderson.accelerate(x, next);
        x = std::move(next);
        if (map.error(x) < tolerance) return k;
    }
    return limit + 1;
}

// The iterates of two accelerations of one map after `steps` steps from 0.
std::pair<std::vector<double>, std::vector<double>>
side_by_side(const AffineMap& map, AndersonAcceleration& a, AndersonAcceleration& b, int steps) {
    const std::size_t n = std::size_t(map.c.size());
    std::vector<double> x(n, 0.0), y(n, 0.0);
    for (int k = 0; k < steps; ++k) {
        std::vector<double> gx = map(x), gy = map(y);
        a.accelerate(x, gx);
        b.accelerate(y, gy);
        x = std::move(gx), y = std::move(gy);
    }
    return {x, y};
}

} // namespace

TEST(Anderson, FindsTheFixedPointOfAnAffineMapInNPlusOneSteps) {
    const int n = 8;
    const AffineMap map(n, 0.9, 11);
    // Plain iteration: the slow mode 0.9 needs about log(1e-9) / log(0.9) = 197 steps.
    const int plain = iterations_to(map, 0, 1e-9, 1000);
    EXPECT_GT(plain, 150);
    // Full memory: G(x_0) is the first iterate, then n more steps span the Krylov space.
    const int accelerated = iterations_to(map, n, 1e-9, 1000);
    std::printf("affine map n = %d: plain %d, Anderson(%d) %d iterations to 1e-9\n", n, plain, n,
                accelerated);
    EXPECT_LE(accelerated, n + 2);
}

TEST(Anderson, AShortMemoryStillBeatsThePlainIterationOnASlowContraction) {
    const AffineMap map(60, 0.97, 5);
    const int plain = iterations_to(map, 0, 1e-8, 5000);
    const int depth3 = iterations_to(map, 3, 1e-8, 5000);
    const int depth8 = iterations_to(map, 8, 1e-8, 5000);
    std::printf(
        "n = 60, radius 0.97: plain %d, Anderson(3) %d, Anderson(8) %d iterations to 1e-8\n", plain,
        depth3, depth8);
    EXPECT_LT(depth3, plain / 3);
    EXPECT_LT(depth8, plain / 3);
}

TEST(Anderson, AHistoryReadBackContinuesBitForBit) {
    const AffineMap map(20, 0.95, 3);
    const std::size_t n = 20;
    const std::vector<double> weight(n, 0.5);
    AndersonAcceleration straight(4, weight, one_rank());
    std::vector<double> x(n, 0.0);
    for (int k = 0; k < 7; ++k) { // more steps than the depth: the ring has wrapped
        std::vector<double> next = map(x);
        straight.accelerate(x, next);
        x = std::move(next);
    }
    const AndersonHistory history = straight.history();
    ASSERT_EQ(history.stored(), 4);
    AndersonAcceleration restarted(4, weight, one_rank());
    restarted.restore(history);
    std::vector<double> a = map(x), b = a;
    straight.accelerate(x, a);
    restarted.accelerate(x, b);
    EXPECT_EQ(a, b);
    // A history that does not fit the depth is refused.
    AndersonAcceleration shallow(2, weight, one_rank());
    EXPECT_THROW(shallow.restore(history), std::exception);
}

TEST(Anderson, TheWeightsEnterTheLeastSquaresProblem) {
    const AffineMap map(10, 0.9, 7);
    const std::size_t n = 10;
    std::vector<double> uneven(n, 1.0);
    uneven[0] = 1e3;
    AndersonAcceleration plain_weights(3, std::vector<double>(n, 1.0), one_rank());
    AndersonAcceleration weighted(3, uneven, one_rank());
    const auto [x, y] = side_by_side(map, plain_weights, weighted, 3);
    double difference = 0.0;
    for (std::size_t e = 0; e < n; ++e)
        difference = std::max(difference, std::abs(x[e] - y[e]));
    EXPECT_GT(difference, 1e-6); // the first step is G(0) for both; the later ones differ
}

TEST(Anderson, AWeightPatternIsRepeatedAlongTheVector) {
    const AffineMap map(12, 0.9, 9);
    const std::size_t n = 12;
    std::vector<double> whole(n);
    for (std::size_t e = 0; e < n; ++e)
        whole[e] = e % 3 == 0 ? 5.0 : (e % 3 == 1 ? 0.2 : 1.0);
    AndersonAcceleration by_pattern(3, {5.0, 0.2, 1.0}, one_rank());
    AndersonAcceleration by_entry(3, whole, one_rank());
    const auto [x, y] = side_by_side(map, by_pattern, by_entry, 6);
    EXPECT_EQ(x, y);
    std::vector<double> odd(n + 1, 0.0), mapped(n + 1, 0.0);
    EXPECT_THROW(by_pattern.accelerate(odd, mapped), std::exception); // 13 entries, period 3
}
