// The parts of an unsteady run that move, built on the undeformed mesh in the order the
// coupling needs them: the case's rigid motion (one source for the mesh and the
// spinning-body terms), the mesh motion, and for a coupled case the modal interface (mode
// shapes at the wall), one RBF morph per mode, and the structure (HLM on rank 0) whose
// omega(t) is that rigid motion's. What the app and the tests both assemble.
#pragma once

#include "coupling/aeroelastic_case.hpp"
#include "coupling/modal_interface.hpp"
#include "coupling/structure_participant.hpp"
#include "motion/mesh_motion.hpp"

#include <memory>
#include <vector>

namespace spinflex {

struct MovingParts {
    RigidMotion rigid;                               // empty: no rigid motion
    std::unique_ptr<MeshMotion> motion;              // null: a fixed mesh
    std::unique_ptr<ModalInterface> modal;           // coupled cases only
    std::unique_ptr<StructureParticipant> structure; // coupled cases only
    std::vector<SelectionReport> selections;         // the RBF morph of each mode
    double support_radius_m = 0.0;
    double seconds_morph = 0.0;  // the time of the modal morphs
    bool morph_restored = false; // the morphs came from saved_morph, no selection
};

// coupled: null for a run without a structure. saved_morph: a checkpoint's "modal_morph"
// component (MeshMotion::save_modal_morph), used when it fits this case. Collective.
MovingParts make_moving_parts(const Communicator& communicator, DistributedMesh& mesh,
                              const FlowCase& flow, const CoupledCase* coupled,
                              const ComponentState* saved_morph = nullptr);

} // namespace spinflex
