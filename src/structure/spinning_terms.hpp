// Inertia terms of the generalized aeroelastic equations of a spinning flexible body
// (Li & Ye 2019), computed once from the lumped masses:
//   h_jk = sum_i (phi_ij x phi_ik) dm_i                                 (h_jk = -h_kj)
//   J_j  = sum_i [2 (r_i . phi_ij) E - (r_i phi_ij^T + phi_ij r_i^T)] dm_i
//   J_jk = sum_i [2 (phi_ij . phi_ik) E - (phi_ij phi_ik^T + phi_ik phi_ij^T)] dm_i
// with r_i the mass position relative to the centre of mass (body frame), phi_ij its
// translation in mode j and E the identity.
#pragma once

#include "structure/modal_model.hpp"

#include <Eigen/Dense>

#include <vector>

namespace spinflex {

struct SpinningTerms {
    int modes = 0;
    std::vector<Eigen::Vector3d> h;  // h[j * modes + k], kg m^2
    std::vector<Eigen::Matrix3d> J1; // J_j, kg m^2 per unit eta
    std::vector<Eigen::Matrix3d> J2; // J_jk, kg m^2 per unit eta^2
    const Eigen::Vector3d& h_of(int j, int k) const { return h[j * modes + k]; }
    const Eigen::Matrix3d& J_of(int j, int k) const { return J2[j * modes + k]; }
};

SpinningTerms compute_spinning_terms(const ModalModel& model);

} // namespace spinflex
