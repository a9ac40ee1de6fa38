// Supersonic outflow: every characteristic leaves, the interior state is extrapolated.
#include "flow/bc/boundary_condition.hpp"

namespace spinflex {

Primitive supersonic_outflow_ghost(const Primitive& interior) {
    return interior;
}

} // namespace spinflex
