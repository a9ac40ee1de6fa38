#include "structure/structure_config.hpp"

#include "core/constants.hpp"
#include "core/error.hpp"
#include "core/yaml_config.hpp"
#include "structure/grid_bilinear_shapes.hpp"
#include "structure/modal_file.hpp"

namespace spinflex {
namespace {

BeamDefinition read_beam(const ConfigSection& section) {
    section.allow_only({"length", "bending_stiffness", "mass_per_length", "elements",
                        "bending_pairs", "damping_ratio", "point_masses", "fin_sets"});
    BeamDefinition beam;
    beam.length_m = section.number("length");
    beam.bending_stiffness_N_m2 = section.number("bending_stiffness");
    beam.mass_per_length_kg_per_m = section.number("mass_per_length");
    beam.elements = section.count("elements", 200, 4, 100000);
    beam.bending_pairs = section.count("bending_pairs", 4, 1, 20);
    beam.damping_ratio = section.number("damping_ratio", 0.0);
    if (beam.length_m <= 0) section.fail("length", "must be positive (m)");
    if (beam.bending_stiffness_N_m2 <= 0)
        section.fail("bending_stiffness", "must be positive (N m^2)");
    if (beam.mass_per_length_kg_per_m <= 0)
        section.fail("mass_per_length", "must be positive (kg/m)");
    if (section.has("point_masses")) {
        for (const auto& node : section.node()["point_masses"]) {
            const ConfigSection point(node, section.file(), "structure.beam.point_masses");
            point.allow_only({"x", "mass"});
            beam.point_masses.push_back({point.number("x"), point.number("mass")});
            if (beam.point_masses.back().x_m < 0 || beam.point_masses.back().x_m > beam.length_m)
                point.fail("x", "point mass outside the beam");
            if (beam.point_masses.back().mass_kg < 0) point.fail("mass", "must not be negative");
        }
    }
    if (section.has("fin_sets")) {
        for (const auto& node : section.node()["fin_sets"]) {
            const ConfigSection fin(node, section.file(), "structure.beam.fin_sets");
            fin.allow_only({"marker", "x"});
            beam.fin_sets.push_back({fin.text("marker"), fin.number("x")});
        }
    }
    return beam;
}

StructureCase read_grid(const ConfigSection& section) {
    section.allow_only({"file", "modes", "frequencies_hz", "generalized_mass_lbf_s2_per_in",
                        "damping_ratio", "interpolation"});
    const int modes = section.required_count("modes", 1, 6);
    const std::vector<double> frequencies = section.numbers("frequencies_hz");
    if (modes < 1 || int(frequencies.size()) != modes)
        section.fail("frequencies_hz",
                     "needs one frequency per mode (" + std::to_string(modes) + ")");
    const ModalGrid grid = read_agard_modes(section.file_path("file"), modes);
    StructureCase result;
    result.modal.name = "grid";
    result.modal.frequencies_rad_per_s.resize(modes);
    for (int j = 0; j < modes; ++j)
        result.modal.frequencies_rad_per_s[j] = 2 * constants::pi * frequencies[j];
    result.modal.generalized_masses_kg = Eigen::VectorXd::Constant(
        modes, generalized_mass_si(section.number("generalized_mass_lbf_s2_per_in")));
    result.modal.damping_ratios =
        Eigen::VectorXd::Constant(modes, section.number("damping_ratio", 0.0));
    const std::string interpolation = section.text("interpolation", "thin_plate_spline");
    if (interpolation == "thin_plate_spline")
        result.shapes = std::make_shared<GridModeShapes>(grid);
    else if (interpolation == "bilinear")
        result.shapes = std::make_shared<GridBilinearShapes>(grid);
    else
        section.fail("interpolation", "unknown interpolation '" + interpolation +
                                          "' (valid: thin_plate_spline, bilinear)");
    return result;
}

} // namespace

StructureCase read_structure_section(const ConfigSection& section) {
    if (section.has("file")) {
        section.allow_only({"file"});
        return read_structure_config(section.file_path("file"));
    }
    if (section.has("spin_rate"))
        section.fail("spin_rate", "the spin is not a structure key: give it once, as "
                                  "motion.spin_rate of the case (it drives the mesh and the "
                                  "spinning-body terms alike)");
    section.allow_only({"model", "beam", "grid", "modal_file"});
    const std::string model = section.text("model");
    StructureCase result;
    if (model == "beam") {
        auto beam = std::make_shared<BeamModel>(read_beam(section.section("beam")));
        result.modal = beam->modal();
        result.shapes = beam;
        result.beam = beam;
        result.has_centre_of_mass = true;
        result.centre_of_mass_m = {beam->planar().centre_of_mass_x_m, 0.0, 0.0};
    } else if (model == "grid") {
        result = read_grid(section.section("grid"));
    } else if (model == "modal_file") {
        result.modal = read_modal_file(section.file_path("modal_file"));
    } else {
        section.fail("model", "unknown model '" + model + "' (valid: beam, grid, modal_file)");
    }
    result.modal.check();
    result.source = section.location();
    return result;
}

StructureCase read_structure_config(const std::string& path) {
    const ConfigSection root = ConfigSection::load(path);
    return read_structure_section(root.section("structure"));
}

} // namespace spinflex
