// Modal HDF5 file, written and read by spinflex, so that users can bring modes from
// their own FE code. Layout (SI units, stored as attributes "units"):
//   /modal/frequencies_rad_per_s (N), /modal/generalized_masses_kg (N),
//   /modal/damping_ratios (N), /modal/lumped/positions_m (P x 3, from the centre of
//   mass, body frame), /modal/lumped/masses_kg (P), /modal/lumped/shapes_m (N*P x 3,
//   mode-major).
#pragma once

#include "structure/modal_model.hpp"

#include <string>

namespace spinflex {

void write_modal_file(const std::string& path, const ModalModel& model);
ModalModel read_modal_file(const std::string& path);

} // namespace spinflex
