// The `structure` section of a case file: which modal model (beam finite elements,
// a tabulated modal grid, or a modal HDF5 file) and its data, inline or in a file:
//   structure:
//     model: beam | grid | modal_file
//     beam: {length, bending_stiffness, mass_per_length, elements, bending_pairs,
//            damping_ratio, point_masses: [{x, mass}], fin_sets: [{marker, x}]}
//     grid: {file, modes, frequencies_hz, generalized_mass_lbf_s2_per_in, damping_ratio,
//            interpolation: thin_plate_spline (default) | bilinear}
//     modal_file: FILE.h5
//   structure: {file: structure.yaml}     (its `structure` section; path relative to the case)
// The spin is not a property of the structure: it is the case's rigid motion (the
// `motion` section), given once for the mesh and the spinning-body terms.
#pragma once

#include "core/yaml_config.hpp"
#include "structure/agard_modes.hpp"
#include "structure/beam_model.hpp"

#include <memory>
#include <string>

namespace spinflex {

struct StructureCase {
    ModalModel modal;
    std::shared_ptr<const ModeShapeField> shapes; // null for a modal file without shapes
    std::shared_ptr<const BeamModel> beam;        // the beam model when model: beam
    // The structure's centre of mass in the mesh's (body) frame when the model knows it
    // (the beam: on its axis), m; the rigid motion turns about it.
    bool has_centre_of_mass = false;
    Vec3 centre_of_mass_m;
    std::string source; // "file:line" of the section, for messages
};

// The `structure` section (inline, or {file: ...}).
StructureCase read_structure_section(const ConfigSection& section);
// A file with a `structure` section.
StructureCase read_structure_config(const std::string& path);

} // namespace spinflex
