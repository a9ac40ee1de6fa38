#include "coupling/moving_parts.hpp"

#include "mesh/quality.hpp"

#include <chrono>
#include <cmath>

namespace spinflex {
namespace {

// The largest extent of the wall (bounding-box diagonal over all ranks), m.
double wall_extent(const Communicator& communicator, const Mesh& mesh, const std::string& marker) {
    std::vector<double> low{1e300, 1e300, 1e300}, high{-1e300, -1e300, -1e300};
    for (Index f = mesh.interior_face_count; f < mesh.face_count(); ++f) {
        if (!marker_matches(mesh.marker_names[mesh.face_marker[f]], marker)) continue;
        for (Index n : mesh.nodes_of_face(f))
            for (int k = 0; k < 3; ++k) {
                low[k] = std::min(low[k], mesh.nodes[n][k]);
                high[k] = std::max(high[k], mesh.nodes[n][k]);
            }
    }
    double diagonal = 0.0;
    for (int k = 0; k < 3; ++k) {
        const double extent = communicator.max(high[k]) + communicator.max(-low[k]);
        diagonal += extent * extent;
    }
    return std::sqrt(diagonal);
}

} // namespace

MovingParts make_moving_parts(const Communicator& communicator, DistributedMesh& mesh,
                              const FlowCase& flow, const CoupledCase* coupled,
                              const ComponentState* saved_morph) {
    MovingParts parts;
    if (flow.motion.type == "spin") parts.rigid = constant_spin(flow.motion.spin_rate_rad_per_s);
    if (!coupled && flow.motion.type == "none") return parts;
    MeshMotionSettings settings = coupled ? coupled->aeroelastic.mesh_motion : MeshMotionSettings{};
    settings.centre_of_mass_m = flow.motion.centre_of_mass_m;
    settings.rigid = parts.rigid;
    // Default support radius: half the wall's extent (a slender body bends as a whole).
    if (coupled && coupled->aeroelastic.default_support_radius)
        settings.rbf.support_radius_m =
            0.5 * wall_extent(communicator, mesh.mesh, coupled->aeroelastic.wall_marker);
    parts.support_radius_m = settings.rbf.support_radius_m;
    parts.motion = std::make_unique<MeshMotion>(communicator, mesh, settings);
    if (!coupled) return parts;

    const auto begin = std::chrono::steady_clock::now();
    const AeroelasticSettings& a = coupled->aeroelastic;
    parts.modal =
        std::make_unique<ModalInterface>(communicator, mesh.mesh, *coupled->structure.shapes,
                                         a.modes, a.wall_marker, parts.motion->wall_nodes());
    parts.selections = parts.motion->set_modal_fields(parts.modal->node_shapes(), saved_morph);
    parts.morph_restored = parts.motion->modal_morph_restored();
    parts.seconds_morph =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();

    Eigen::VectorXd x0(2 * Eigen::Index(a.modes.size()));
    x0 << a.initial_displacement, a.initial_velocity;
    const RigidMotion rigid = parts.rigid;
    parts.structure = std::make_unique<StructureParticipant>(
        communicator, AeroelasticEquations(coupled->structure.modal), flow.time.time_step_s, x0,
        [rigid](double t) {
            const BodyRates rates = body_rates(rigid, t);
            return AngularMotion{rates.omega_rad_per_s, rates.omega_dot_rad_per_s2};
        });
    return parts;
}

} // namespace spinflex
