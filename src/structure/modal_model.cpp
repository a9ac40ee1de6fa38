#include "structure/modal_model.hpp"

#include "core/error.hpp"

namespace spinflex {

Eigen::MatrixXd ModalModel::mass() const {
    return generalized_masses_kg.asDiagonal();
}

Eigen::MatrixXd ModalModel::stiffness() const {
    return (generalized_masses_kg.array() * frequencies_rad_per_s.array().square())
        .matrix()
        .asDiagonal();
}

Eigen::MatrixXd ModalModel::damping() const {
    return (2.0 * damping_ratios.array() * frequencies_rad_per_s.array() *
            generalized_masses_kg.array())
        .matrix()
        .asDiagonal();
}

void ModalModel::check() const {
    const int n = mode_count();
    if (n == 0) throw Error("modal model '" + name + "' has no modes");
    if (generalized_masses_kg.size() != n || damping_ratios.size() != n)
        throw Error("modal model '" + name +
                    "': frequencies, generalized masses and damping ratios differ in count");
    for (int j = 0; j < n; ++j) {
        if (!(generalized_masses_kg[j] > 0.0))
            throw Error("modal model '" + name + "': generalized mass of mode " +
                        std::to_string(j + 1) + " is not positive");
        if (!(frequencies_rad_per_s[j] >= 0.0))
            throw Error("modal model '" + name + "': negative frequency of mode " +
                        std::to_string(j + 1));
    }
    if (lumped.count() > 0) {
        if (lumped.positions_m.size() != lumped.count() || int(lumped.shapes.size()) != n)
            throw Error("modal model '" + name +
                        "': lumped masses, positions and shapes differ in count");
        for (const auto& shape : lumped.shapes)
            if (shape.size() != lumped.count())
                throw Error("modal model '" + name + "': shape of wrong length");
    }
}

} // namespace spinflex
