// Thin-plate spline interpolation in a plane: f(p) = sum_i w_i r_i^2 ln r_i + a0 + a1 x
// + a2 y. It interpolates the data exactly at the centres and reproduces linear fields
// exactly everywhere; it is the usual choice for moving wing-plane modal data (AGARD
// 445.6's 11 x 11 grid) to the CFD surface (Harder & Desmarais 1972).
#pragma once

#include <Eigen/Dense>

#include <vector>

namespace spinflex {

class ThinPlateSpline {
  public:
    // centres: n x 2; values: n x m (m fields interpolated together).
    ThinPlateSpline(const Eigen::MatrixX2d& centres, const Eigen::MatrixXd& values);
    Eigen::RowVectorXd evaluate(double x, double y) const;

  private:
    Eigen::MatrixX2d centres_;
    Eigen::MatrixXd weights_; // (n + 3) x m
};

} // namespace spinflex
