#include "coupling/aeroelastic_case.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace spinflex {
namespace {

Eigen::VectorXd per_mode(const ConfigSection& section, const std::string& key, int modes,
                         const char* unit) {
    if (!section.has(key)) return Eigen::VectorXd::Zero(modes);
    const std::vector<double> values = section.numbers(key);
    if (int(values.size()) != modes)
        section.fail(key, "needs one value per mode used (" + std::to_string(modes) + "), in " +
                              unit + "; found " + std::to_string(values.size()));
    return Eigen::Map<const Eigen::VectorXd>(values.data(), modes);
}

std::vector<int> modes_used(const ConfigSection& section, int available) {
    std::vector<int> modes;
    if (!section.has("modes")) {
        for (int j = 0; j < available; ++j)
            modes.push_back(j);
        return modes;
    }
    for (long long mode : section.integers("modes")) {
        if (mode < 1 || mode > available)
            section.fail("modes", "mode " + std::to_string(mode) +
                                      " does not exist (the model has " +
                                      std::to_string(available) + ", numbered from 1)");
        if (std::find(modes.begin(), modes.end(), int(mode - 1)) != modes.end())
            section.fail("modes", "mode " + std::to_string(mode) + " is listed twice");
        modes.push_back(int(mode - 1));
    }
    if (modes.empty()) section.fail("modes", "needs at least one mode");
    return modes;
}

void read_mesh_motion(const ConfigSection& section, AeroelasticSettings& settings) {
    section.allow_only({"basis", "support_radius", "tolerance", "blend_inner", "blend_outer",
                        "static_markers", "sliding_markers", "min_volume_ratio",
                        "max_support_points", "selection_batch"});
    MeshMotionSettings& motion = settings.mesh_motion;
    if (section.has("basis")) {
        try {
            motion.rbf.basis = rbf_basis_from_name(section.text("basis"));
        } catch (const Error& error) {
            section.fail("basis", error.what());
        }
    }
    if (section.has("support_radius")) {
        motion.rbf.support_radius_m = section.number("support_radius");
        if (!(motion.rbf.support_radius_m > 0))
            section.fail("support_radius", "must be positive (m)");
        settings.default_support_radius = false;
    }
    motion.rbf.tolerance = section.number("tolerance", motion.rbf.tolerance);
    if (!(motion.rbf.tolerance > 0 && motion.rbf.tolerance < 1))
        section.fail("tolerance", "must lie between 0 and 1 (wall error relative to max |d|)");
    motion.rbf.max_support_points =
        section.count("max_support_points", motion.rbf.max_support_points, 1, 100000);
    motion.rbf.batch = section.count("selection_batch", motion.rbf.batch, 1, 1000);
    motion.blend_inner_m = section.number("blend_inner", -1.0);
    motion.blend_outer_m = section.number("blend_outer", -1.0);
    if (section.has("blend_inner") && motion.blend_inner_m < 0)
        section.fail("blend_inner", "must not be negative (m)");
    if (section.has("blend_outer") && !(motion.blend_outer_m > std::max(0.0, motion.blend_inner_m)))
        section.fail("blend_outer", "must exceed blend_inner (m)");
    if (section.has("static_markers")) motion.static_markers = section.texts("static_markers");
    if (section.has("sliding_markers")) motion.sliding_markers = section.texts("sliding_markers");
    motion.min_volume_ratio = section.number("min_volume_ratio", 0.0);
    if (motion.min_volume_ratio < 0 || motion.min_volume_ratio >= 1)
        section.fail("min_volume_ratio", "must lie in [0, 1)");
}

void reconcile_motion(const StructureCase& structure, FlowCase& flow) {
    MotionSettingsConfig& motion = flow.motion;
    if (!structure.has_centre_of_mass) return;
    const Vec3& cg = structure.centre_of_mass_m;
    if (motion.has_centre_of_mass) {
        const Vec3 difference = motion.centre_of_mass_m - cg;
        if (norm(difference) > 1e-6) {
            char message[400];
            std::snprintf(message, sizeof message,
                          "the rigid motion turns about the structure's centre of mass, but "
                          "motion.centre_of_mass = (%.6g, %.6g, %.6g) m (%s) differs from the "
                          "structural model's (%.6g, %.6g, %.6g) m (%s): remove the key or make "
                          "them agree",
                          motion.centre_of_mass_m.x, motion.centre_of_mass_m.y,
                          motion.centre_of_mass_m.z, motion.source.c_str(), cg.x, cg.y, cg.z,
                          structure.source.c_str());
            throw Error(message);
        }
    }
    motion.centre_of_mass_m = cg;
    motion.has_centre_of_mass = true;
}

} // namespace

bool has_coupled_sections(const ConfigSection& root) {
    return root.has("aeroelastic") || root.has("structure");
}

CoupledCase read_coupled_case(const ConfigSection& root, FlowCase& flow) {
    if (!root.has("structure"))
        root.fail("aeroelastic", "a coupled case needs a 'structure' section");
    if (!root.has("aeroelastic"))
        root.fail("structure", "a case with a structure needs an 'aeroelastic' section (an "
                               "empty one, {}, takes the defaults)");
    if (!flow.time.unsteady) root.fail("aeroelastic", "a coupled run needs time.mode: unsteady");
    CoupledCase result;
    result.structure = read_structure_section(root.section("structure"));
    if (!result.structure.shapes)
        root.fail("structure", "a coupled run needs mode shapes at the wall (model beam or grid; "
                               "a modal file has none)");
    const ConfigSection section = root.section("aeroelastic");
    section.allow_only({"modes", "initial_displacement", "initial_velocity", "release_step",
                        "damping_ratio", "aerodynamics", "wall_marker", "force_tolerance",
                        "force_stop_min_drop_orders", "mesh_motion"});
    AeroelasticSettings& settings = result.aeroelastic;
    ModalModel& modal = result.structure.modal;
    settings.modes = modes_used(section, modal.mode_count());
    modal = select_modes(modal, settings.modes);
    const int n = modal.mode_count();
    settings.initial_displacement = per_mode(section, "initial_displacement", n, "modal units");
    settings.initial_velocity = per_mode(section, "initial_velocity", n, "1/s");
    settings.release_step = section.count("release_step", 0, 0);
    if (section.has("damping_ratio")) {
        const YAML::Node node = section.node()["damping_ratio"];
        const Eigen::VectorXd ratios =
            node.IsSequence() ? per_mode(section, "damping_ratio", n, "fractions of critical")
                              : Eigen::VectorXd::Constant(n, section.number("damping_ratio"));
        if ((ratios.array() < 0).any()) section.fail("damping_ratio", "must not be negative");
        modal.damping_ratios = ratios;
    }
    settings.aerodynamics = section.flag("aerodynamics", true);
    settings.wall_marker = section.text("wall_marker", settings.wall_marker);
    settings.force_tolerance = section.number("force_tolerance", 0.0);
    if (settings.force_tolerance < 0) section.fail("force_tolerance", "must not be negative");
    settings.force_stop_min_drop_orders = section.number("force_stop_min_drop_orders", 0.0);
    if (section.has("force_stop_min_drop_orders")) {
        if (!(settings.force_tolerance > 0))
            section.fail("force_stop_min_drop_orders",
                         "needs force_tolerance (the stop it bounds)");
        if (!(settings.force_stop_min_drop_orders >= 0 &&
              settings.force_stop_min_drop_orders < flow.time.subiteration_drop_orders)) {
            char message[160];
            std::snprintf(message, sizeof message,
                          "must be at least 0 and below time.subiteration_drop_orders (%g), "
                          "where the residual alone ends the sub-iterations",
                          flow.time.subiteration_drop_orders);
            section.fail("force_stop_min_drop_orders", message);
        }
    }
    settings.mesh_motion.wall_marker = settings.wall_marker;
    // Up to 4 support points per greedy iteration: each mode's morph is selected once, but
    // one point at a time took 22 s for the coarse missile's 8 modes (batches of 4: 6 s on
    // 2 ranks). Batches of 16 (3.9 s) gave a morph on which the first Newton-Krylov
    // sub-iterations of the coupled missile stalled at 2 orders (4-7 sub-iterations to 3
    // orders with 1 or 4): the sub-iterations are that sensitive to the volume field.
    settings.mesh_motion.rbf.batch = 4;
    if (section.has("mesh_motion")) read_mesh_motion(section.section("mesh_motion"), settings);
    modal.check();
    reconcile_motion(result.structure, flow);
    return result;
}

} // namespace spinflex
