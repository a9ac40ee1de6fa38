#include "structure/thin_plate_spline.hpp"

#include "core/error.hpp"

#include <cmath>

namespace spinflex {
namespace {
double kernel(double r2) {
    return r2 > 0.0 ? 0.5 * r2 * std::log(r2) : 0.0;
} // r^2 ln r
} // namespace

ThinPlateSpline::ThinPlateSpline(const Eigen::MatrixX2d& centres, const Eigen::MatrixXd& values)
    : centres_(centres) {
    const int n = int(centres.rows());
    if (n < 3 || values.rows() != n)
        throw Error("thin-plate spline: need at least 3 centres and one value each");
    Eigen::MatrixXd system = Eigen::MatrixXd::Zero(n + 3, n + 3);
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j)
            system(i, j) = kernel((centres.row(i) - centres.row(j)).squaredNorm());
        system(i, n) = system(n, i) = 1.0;
        system(i, n + 1) = system(n + 1, i) = centres(i, 0);
        system(i, n + 2) = system(n + 2, i) = centres(i, 1);
    }
    Eigen::MatrixXd right = Eigen::MatrixXd::Zero(n + 3, values.cols());
    right.topRows(n) = values;
    const Eigen::FullPivLU<Eigen::MatrixXd> lu(system);
    if (!lu.isInvertible()) throw Error("thin-plate spline: centres are collinear or repeated");
    weights_ = lu.solve(right);
}

Eigen::RowVectorXd ThinPlateSpline::evaluate(double x, double y) const {
    const int n = int(centres_.rows());
    Eigen::RowVectorXd basis(n + 3);
    for (int i = 0; i < n; ++i) {
        const double dx = x - centres_(i, 0), dy = y - centres_(i, 1);
        basis[i] = kernel(dx * dx + dy * dy);
    }
    basis[n] = 1.0;
    basis[n + 1] = x;
    basis[n + 2] = y;
    return basis * weights_;
}

} // namespace spinflex
