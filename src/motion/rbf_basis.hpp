// Radial basis functions for mesh morphing, registered by name: Wendland's compactly
// supported C0, C2 (default), C4 functions of r = distance / support radius, and the
// thin-plate spline r^2 ln r (global support; used with a linear polynomial).
#pragma once

#include <string>

namespace spinflex {

enum class RbfBasis { wendland_c0, wendland_c2, wendland_c4, thin_plate_spline };

RbfBasis rbf_basis_from_name(const std::string& name); // "wendland_c0" ... "thin_plate_spline"
std::string name(RbfBasis basis);
bool compact_support(RbfBasis basis);
// phi(r), r = distance / support radius (>= 0); zero for r >= 1 with compact support.
double rbf_value(RbfBasis basis, double r);

} // namespace spinflex
