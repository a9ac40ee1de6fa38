#include "structure/spinning_terms.hpp"

namespace spinflex {
namespace {
Eigen::Vector3d to_eigen(const Vec3& v) {
    return {v.x, v.y, v.z};
}
} // namespace

SpinningTerms compute_spinning_terms(const ModalModel& model) {
    const int n = model.mode_count();
    SpinningTerms terms;
    terms.modes = n;
    terms.h.assign(std::size_t(n) * n, Eigen::Vector3d::Zero());
    terms.J1.assign(n, Eigen::Matrix3d::Zero());
    terms.J2.assign(std::size_t(n) * n, Eigen::Matrix3d::Zero());
    const Eigen::Matrix3d E = Eigen::Matrix3d::Identity();
    const LumpedMasses& lumped = model.lumped;
    for (std::size_t i = 0; i < lumped.count(); ++i) {
        const double dm = lumped.masses_kg[i];
        const Eigen::Vector3d r = to_eigen(lumped.positions_m[i]);
        for (int j = 0; j < n; ++j) {
            const Eigen::Vector3d phi_j = to_eigen(lumped.shapes[j][i]);
            terms.J1[j] +=
                (2.0 * r.dot(phi_j) * E - (r * phi_j.transpose() + phi_j * r.transpose())) * dm;
            for (int k = 0; k < n; ++k) {
                const Eigen::Vector3d phi_k = to_eigen(lumped.shapes[k][i]);
                terms.h[j * n + k] += phi_j.cross(phi_k) * dm;
                terms.J2[j * n + k] += (2.0 * phi_j.dot(phi_k) * E -
                                        (phi_j * phi_k.transpose() + phi_k * phi_j.transpose())) *
                                       dm;
            }
        }
    }
    return terms;
}

} // namespace spinflex
