// The `structure` section of a case file: which modal model (beam finite elements,
// a tabulated modal grid, or a modal HDF5 file), its data, and the spin rate.
//   structure:
//     model: beam | grid | modal_file
//     beam: {length, bending_stiffness, mass_per_length, elements, bending_pairs,
//            damping_ratio, point_masses: [{x, mass}], fin_sets: [{marker, x}]}
//     grid: {file, modes, frequencies_hz, generalized_mass_lbf_s2_per_in}
//     modal_file: FILE.h5
//     spin_rate: rad/s about the body x axis (default 0)
#pragma once

#include "structure/agard_modes.hpp"
#include "structure/beam_model.hpp"

#include <memory>
#include <string>

namespace spinflex {

struct StructureCase {
    ModalModel modal;
    std::shared_ptr<const ModeShapeField> shapes; // null for a modal file without shapes
    std::shared_ptr<const BeamModel> beam;        // the beam model when model: beam
    double spin_rate_rad_per_s = 0.0;
};

StructureCase read_structure_config(const std::string& path);

} // namespace spinflex
