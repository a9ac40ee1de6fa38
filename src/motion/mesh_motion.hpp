// Mesh motion of a rank's part of the mesh: the object the time loop calls once per
// physical step. It combines the rigid motion (spin, attitude, translation) with the RBF
// morphing of the elastic wall displacement given in the body frame:
//   x(t) = T_BI(t) (x0 + d(x0, t) - r_cg0) + r_cg0 + r_cg(t),
// x0 the node positions when the object was made (the undeformed mesh, body frame =
// inertial frame at t = 0).
//
// Two ways to give d: wall displacements at every update (RBF re-solved, support points
// re-selected when the error grows), or, for a modal structure, whose wall displacement
// is linear in the modal coordinates, the wall shape of each mode once
// (set_modal_fields: one RBF morph per mode, D_j at every node) and then eta at every
// update: d = sum_j eta_j D_j, exact, no selection in the time loop. The morphs (each
// mode's RBF solution) can be saved and given back to set_modal_fields on a restart,
// which then skips the selections (on the paper-size missile minutes of each start).
// with d exact on the wall nodes, RBF-interpolated and blended smoothly to zero between
// blend_inner and blend_outer (distance to the wall) and towards the static boundaries
// (smoothstep of d_static / (d_wall + d_static)) in the volume, zero on static
// markers (far field) and without its normal component on sliding markers (a symmetry
// plane, assumed planar). Support points come from every rank's wall nodes (gathered),
// the selection runs identically on every rank, and each rank evaluates its own nodes,
// so owned and halo nodes are bit-identical everywhere. After each update the mesh
// geometry is recomputed and checked; an invalid cell calls on_invalid_mesh (for a
// checkpoint) and throws InvalidMeshError naming the worst cell and its location.
#pragma once

#include "core/error.hpp"
#include "io/component_state.hpp"
#include "motion/rbf_interpolation.hpp"
#include "motion/rigid_motion.hpp"
#include "partition/distributed_mesh.hpp"

#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace spinflex {

struct MeshMotionSettings {
    RbfSettings rbf;
    std::string wall_marker = "wall"; // also covers wall_* markers
    std::vector<std::string> static_markers{"farfield"};
    std::vector<std::string> sliding_markers{"symmetry"};
    double blend_inner_m = -1.0;   // < 0: 0.5 x support radius
    double blend_outer_m = -1.0;   // < 0: support radius
    Vec3 centre_of_mass_m;         // r_cg0, body frame = inertial frame at t = 0
    RigidMotion rigid;             // empty: no rigid motion
    double min_volume_ratio = 0.0; // a cell below this fraction of its initial volume is invalid
};

struct MotionReport {
    int support_points = 0, levels = 0, selection_iterations = 0;
    bool reselected = false;
    double max_wall_error = 0.0; // relative to max |d|
    double seconds_selection = 0.0, seconds_solve = 0.0, seconds_evaluation = 0.0,
           seconds_geometry = 0.0;
    double min_volume_m3 = 0.0, min_volume_ratio = 0.0;
    GlobalIndex worst_cell = -1;
    Vec3 worst_location;
};

class InvalidMeshError : public Error {
  public:
    InvalidMeshError(const std::string& message, MotionReport report)
        : Error(message), report_(report) {}
    const MotionReport& report() const { return report_; }

  private:
    MotionReport report_;
};

class MeshMotion {
  public:
    MeshMotion(const Communicator& communicator, DistributedMesh& mesh,
               MeshMotionSettings settings);

    // Local indices of this rank's wall nodes, in the order update() expects.
    const std::vector<Index>& wall_nodes() const { return wall_nodes_; }
    const std::vector<Vec3>& initial_positions() const { return initial_; }
    // Moves the mesh to time t with the given body-frame wall displacements. Collective.
    MotionReport update(double time_s, std::span<const Vec3> wall_displacements);
    // Modal motion: the body-frame displacement of every wall node (wall_nodes() order)
    // per unit modal coordinate, one vector per mode; morphs each into the volume once.
    // Collective. Returns the selection of each mode.
    // saved: a save_modal_morph() of an earlier run; used (no selection, the same fields
    // bit for bit) when it was made from the same wall shapes with the same RBF settings,
    // ignored otherwise (modal_morph_restored() tells which).
    std::vector<SelectionReport> set_modal_fields(const std::vector<std::vector<Vec3>>& wall_shapes,
                                                  const ComponentState* saved = nullptr);
    // Each mode's RBF solution and selection, with the fingerprint of what they were
    // solved from (the gathered wall shapes and the RBF settings). Same on every rank.
    ComponentState save_modal_morph() const;
    bool modal_morph_restored() const { return morph_restored_; }
    // Moves the mesh to time t with d = sum_j eta_j D_j (after set_modal_fields). Collective.
    MotionReport update_modal(double time_s, std::span<const double> eta);
    int modal_field_count() const { return int(modal_fields_.size()); }
    // Node velocities (inertial frame) of the last update, m/s.
    const std::vector<Vec3>& node_velocities() const { return velocities_; }
    const std::vector<Vec3>& node_displacements() const {
        return displacements_;
    } // body frame, d(x0, t)

    std::function<void(const MotionReport&)> on_invalid_mesh;

  private:
    void gather_wall_points();
    std::vector<Vec3> gather_wall_displacements(std::span<const Vec3> local) const;
    // Body-frame displacement of every local node from the gathered wall displacements
    // and the RBF's current solution (blends, static and sliding markers).
    std::vector<Vec3> volume_displacements(const std::vector<Vec3>& wall) const;
    // Rigid motion of x0 + displacements_ at time t: nodes, velocities, geometry, quality.
    void place(double time_s, MotionReport& report);
    void check_quality(MotionReport& report);

    const Communicator& communicator_;
    DistributedMesh& distributed_;
    MeshMotionSettings settings_;
    std::vector<Vec3> initial_;
    std::vector<double> initial_volume_;
    std::vector<Index> wall_nodes_;
    std::vector<int> wall_global_index_; // per local wall node: index in the global wall set
    std::vector<int> node_wall_index_;   // per local node: global wall index or -1
    std::vector<char> static_node_;
    std::vector<Vec3> sliding_normal_;  // per local node: unit normal, zero if not sliding
    std::vector<double> blend_;         // per local node
    std::vector<double> wall_distance_; // per local node, during set-up
    std::vector<int> contributed_;      // local wall slots this rank sends, in gather order
    std::vector<int> gather_order_;     // gathered slot -> global wall index
    int global_wall_count_ = 0;
    std::unique_ptr<RbfInterpolation> rbf_;
    std::vector<Vec3> displacements_, previous_displacements_, velocities_;
    std::vector<std::vector<Vec3>> modal_fields_; // [mode][local node], body frame, m per unit eta
    std::vector<RbfSolution> modal_solutions_;    // [mode], what save_modal_morph() keeps
    std::vector<double> morph_key_;               // the fingerprint of the modal morphs
    bool morph_restored_ = false;
    double previous_time_ = 0.0;
    bool first_update_ = true;
};

} // namespace spinflex
