#include "motion/rbf_basis.hpp"

#include "core/error.hpp"

#include <cmath>

namespace spinflex {

RbfBasis rbf_basis_from_name(const std::string& text) {
    for (RbfBasis basis : {RbfBasis::wendland_c0, RbfBasis::wendland_c2, RbfBasis::wendland_c4,
                           RbfBasis::thin_plate_spline})
        if (name(basis) == text) return basis;
    throw Error("unknown RBF basis '" + text +
                "' (valid: wendland_c0, wendland_c2, wendland_c4, thin_plate_spline)");
}

std::string name(RbfBasis basis) {
    switch (basis) {
    case RbfBasis::wendland_c0:
        return "wendland_c0";
    case RbfBasis::wendland_c2:
        return "wendland_c2";
    case RbfBasis::wendland_c4:
        return "wendland_c4";
    case RbfBasis::thin_plate_spline:
        return "thin_plate_spline";
    }
    return "?";
}

bool compact_support(RbfBasis basis) {
    return basis != RbfBasis::thin_plate_spline;
}

double rbf_value(RbfBasis basis, double r) {
    if (basis == RbfBasis::thin_plate_spline) return r > 0.0 ? r * r * std::log(r) : 0.0;
    if (r >= 1.0) return 0.0;
    const double s = 1.0 - r;
    switch (basis) {
    case RbfBasis::wendland_c0:
        return s * s;
    case RbfBasis::wendland_c2:
        return s * s * s * s * (4.0 * r + 1.0);
    case RbfBasis::wendland_c4:
        return s * s * s * s * s * s * (35.0 * r * r + 18.0 * r + 3.0) / 3.0;
    default:
        return 0.0;
    }
}

} // namespace spinflex
