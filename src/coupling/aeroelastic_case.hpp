// The coupled sections of a case file, read strictly with the flow sections (one parser
// for the whole coupled case; unknown keys and inconsistent sections are errors naming
// the key and file:line):
//   structure:   the modal model, inline or {file: structure.yaml} (structure_config.hpp)
//   aeroelastic:
//     modes: [1, 2, ...]            modes of the model used, 1-based (default: all)
//     initial_displacement: [...]   eta(0), one per mode used (default 0)
//     initial_velocity: [...]       eta'(0), 1/s (default 0)
//     release_step: N               physical steps run with the structure held at its
//                                   initial state before it moves (default 0)
//     damping_ratio: z | [z1, ...]  structural damping ratios, overriding the model's
//     aerodynamics: true | false    false: Q = 0 (verification of the loop)
//     wall_marker: wall             the wetted surface that moves with the structure
//     force_tolerance: eps          also stop the sub-iterations when the generalized
//                                   forces change by less than eps (relative to max |Q|)
//                                   between two sub-iterations (default 0: residual only)
//     force_stop_min_drop_orders: d  ... once the residual has dropped d orders too
//                                   (default 0: no bound): Q settles in steps whose flow
//                                   elsewhere (the axial force) has not
//     mesh_motion: {basis, support_radius, tolerance, blend_inner, blend_outer,
//                   static_markers, sliding_markers, min_volume_ratio, max_support_points,
//                   selection_batch (greedy points per iteration, default 4)}
// The rigid motion is the case's `motion` section, the only place of the spin rate; it
// turns about the structure's centre of mass (a different centre_of_mass there is an
// error naming both).
#pragma once

#include "core/yaml_config.hpp"
#include "flow/flow_config.hpp"
#include "motion/mesh_motion.hpp"
#include "structure/structure_config.hpp"

#include <Eigen/Dense>

#include <string>
#include <vector>

namespace spinflex {

struct AeroelasticSettings {
    std::vector<int> modes; // 0-based modes of the structural model
    Eigen::VectorXd initial_displacement, initial_velocity;
    long long release_step = 0;
    bool aerodynamics = true;
    std::string wall_marker = "wall";
    double force_tolerance = 0.0;
    double force_stop_min_drop_orders = 0.0; // the stop on Q also needs this residual drop
    MeshMotionSettings mesh_motion;     // rbf, blends, markers; the rigid part is set by the run
    bool default_support_radius = true; // support radius from the wall's size
};

struct CoupledCase {
    StructureCase structure; // restricted to the modes used, damping overridden
    AeroelasticSettings aeroelastic;
};

bool has_coupled_sections(const ConfigSection& root);
// Reads `structure` and `aeroelastic` and reconciles them with the flow case: sets
// flow.motion's centre of mass from the structure's. Throws Error naming file:line.
CoupledCase read_coupled_case(const ConfigSection& root, FlowCase& flow);

} // namespace spinflex
