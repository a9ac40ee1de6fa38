// Supersonic inflow: every characteristic enters, the free stream is imposed.
#include "flow/bc/boundary_condition.hpp"

namespace spinflex {

Primitive supersonic_inflow_ghost(const Primitive& freestream) {
    return freestream;
}

} // namespace spinflex
