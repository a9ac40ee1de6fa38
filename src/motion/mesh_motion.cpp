#include "motion/mesh_motion.hpp"

#include "core/fnv_hash.hpp"
#include "mesh/quality.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <limits>
#include <unordered_map>
#include <unordered_set>

namespace spinflex {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}

bool matches_any(const std::string& marker, const std::vector<std::string>& names) {
    for (const std::string& name : names)
        if (marker_matches(marker, name)) return true;
    return false;
}

// Local nodes on owned boundary faces whose marker is selected.
std::vector<Index> nodes_on_markers(const Mesh& mesh, const std::vector<std::string>& names) {
    std::vector<Index> nodes;
    for (Index f = mesh.interior_face_count; f < mesh.face_count(); ++f)
        if (matches_any(mesh.marker_names[mesh.face_marker[f]], names))
            for (Index n : mesh.nodes_of_face(f))
                nodes.push_back(n);
    std::sort(nodes.begin(), nodes.end());
    nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
    return nodes;
}

// Global ids of the nodes every rank found on the markers (a node on a marker face of
// a ghost cell is known to its rank only through this).
std::unordered_set<GlobalIndex> global_set(const Communicator& c, const Mesh& mesh,
                                           const std::vector<Index>& local) {
    std::vector<std::int64_t> ids;
    for (Index n : local)
        ids.push_back(mesh.node_global_ids[n]);
    const auto all = c.all_gather(ids);
    return {all.begin(), all.end()};
}

// C2 smoothstep: 0 at t <= 0, 1 at t >= 1, zero first and second derivatives at both ends.
double smoothstep(double t) {
    if (t <= 0.0) return 0.0;
    if (t >= 1.0) return 1.0;
    return t * t * t * (10.0 - 15.0 * t + 6.0 * t * t);
}

double smooth_blend_factor(double distance, double inner, double outer) {
    return 1.0 - smoothstep((distance - inner) / (outer - inner));
}

// What the modal morphs are solved from, hashed: the gathered wall displacement of each
// mode and every RBF setting. Two doubles (32-bit halves, exact in a double).
std::vector<double> morph_fingerprint(const std::vector<std::vector<Vec3>>& walls,
                                      const RbfSettings& rbf) {
    Fnv hash;
    hash.add(std::uint64_t(walls.size()));
    for (const std::vector<Vec3>& wall : walls) {
        hash.add(std::uint64_t(wall.size()));
        for (const Vec3& d : wall)
            hash.add(d);
    }
    hash.add(std::uint64_t(rbf.basis)), hash.add(rbf.support_radius_m), hash.add(rbf.tolerance);
    hash.add(std::uint64_t(rbf.double_edge)), hash.add(std::uint64_t(rbf.max_levels));
    hash.add(rbf.level_radius_factor), hash.add(std::uint64_t(rbf.stall_window));
    hash.add(rbf.stall_ratio), hash.add(std::uint64_t(rbf.max_support_points));
    hash.add(std::uint64_t(rbf.batch)), hash.add(rbf.batch_separation);
    return {double(hash.h >> 32), double(hash.h & 0xffffffffu)};
}

// The saved solutions when the saved fingerprint is `key` and every mode is there.
bool restore_solutions(const ComponentState& saved, const std::vector<double>& key,
                       std::vector<RbfSolution>& solutions) {
    const auto fingerprint = saved.values.find("fingerprint");
    if (fingerprint == saved.values.end() || fingerprint->second != key) return false;
    std::vector<RbfSolution> restored(solutions.size());
    for (std::size_t j = 0; j < solutions.size(); ++j) {
        const auto values = saved.values.find("mode_" + std::to_string(j + 1));
        const auto selection = saved.values.find("selection_" + std::to_string(j + 1));
        if (values == saved.values.end() || selection == saved.values.end() ||
            selection->second.size() != 4)
            return false;
        const std::vector<double>& s = selection->second;
        restored[j] = {values->second, {int(s[0]), int(s[1]), int(s[2]), s[3]}};
    }
    solutions = std::move(restored);
    return true;
}

} // namespace

MeshMotion::MeshMotion(const Communicator& communicator, DistributedMesh& distributed,
                       MeshMotionSettings settings)
    : communicator_(communicator), distributed_(distributed), settings_(std::move(settings)) {
    Mesh& mesh = distributed_.mesh;
    initial_ = mesh.nodes;
    initial_volume_ = mesh.cell_volume;
    const double radius = settings_.rbf.support_radius_m;
    if (settings_.blend_inner_m < 0) settings_.blend_inner_m = 0.5 * radius;
    if (settings_.blend_outer_m < 0) settings_.blend_outer_m = radius;
    if (settings_.blend_outer_m <= settings_.blend_inner_m)
        throw Error("mesh motion: blend_outer must exceed blend_inner");

    wall_nodes_ = nodes_on_markers(mesh, {settings_.wall_marker});
    gather_wall_points();

    const Index nodes = mesh.node_count();
    static_node_.assign(nodes, 0);
    const auto static_local = nodes_on_markers(mesh, settings_.static_markers);
    const auto static_ids = global_set(communicator_, mesh, static_local);
    for (Index n = 0; n < nodes; ++n)
        static_node_[n] = static_ids.count(mesh.node_global_ids[n]) > 0;
    // Blend towards the static boundaries: factor smoothstep(d_s / (d_w + d_s)), 1 on the
    // wall and 0 on a static boundary, whatever the distance between them.
    std::vector<double> static_coordinates;
    for (Index n : static_local)
        static_coordinates.insert(static_coordinates.end(),
                                  {initial_[n].x, initial_[n].y, initial_[n].z});
    const auto all_static = communicator_.all_gather(static_coordinates);
    std::vector<Vec3> static_points;
    for (std::size_t k = 0; k + 2 < all_static.size(); k += 3)
        static_points.push_back({all_static[k], all_static[k + 1], all_static[k + 2]});
    const PointGrid static_grid(static_points, settings_.blend_outer_m);
    for (Index n = 0; n < nodes; ++n) {
        if (blend_[n] == 0.0 || static_points.empty()) continue;
        const double to_static = static_grid.nearest_distance(initial_[n]);
        const double to_wall = wall_distance_[n];
        const double t = to_static / (to_static + to_wall);
        blend_[n] *= smoothstep(t);
    }
    wall_distance_.clear();

    sliding_normal_.assign(nodes, Vec3{});
    for (const std::string& marker : settings_.sliding_markers) {
        // The plane's normal: the sum of its area vectors over all ranks.
        std::vector<double> area{0, 0, 0};
        for (Index f = mesh.interior_face_count; f < mesh.face_count(); ++f)
            if (marker_matches(mesh.marker_names[mesh.face_marker[f]], marker)) {
                area[0] += mesh.face_area_vector[f].x, area[1] += mesh.face_area_vector[f].y,
                    area[2] += mesh.face_area_vector[f].z;
            }
        communicator_.sum_in_place(area);
        const Vec3 normal{area[0], area[1], area[2]};
        if (norm(normal) == 0.0) continue;
        const Vec3 unit = normal * (1.0 / norm(normal));
        const auto ids = global_set(communicator_, mesh, nodes_on_markers(mesh, {marker}));
        for (Index n = 0; n < nodes; ++n)
            if (ids.count(mesh.node_global_ids[n])) sliding_normal_[n] = unit;
    }
    displacements_.assign(nodes, Vec3{});
    velocities_.assign(nodes, Vec3{});
}

void MeshMotion::gather_wall_points() {
    const Mesh& mesh = distributed_.mesh;
    std::vector<std::int64_t> ids;
    std::vector<double> coordinates;
    for (Index n : wall_nodes_) {
        ids.push_back(mesh.node_global_ids[n]);
        coordinates.insert(coordinates.end(), {initial_[n].x, initial_[n].y, initial_[n].z});
    }
    const auto counts =
        communicator_.all_gather(std::vector<std::int32_t>{std::int32_t(ids.size())});
    const auto all_ids = communicator_.all_gather(ids);
    const auto all_coordinates = communicator_.all_gather(coordinates);
    // The global wall set, in ascending global id: the same on every rank.
    std::vector<std::int64_t> sorted(all_ids);
    std::sort(sorted.begin(), sorted.end());
    sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
    global_wall_count_ = int(sorted.size());
    std::unordered_map<std::int64_t, int> index_of;
    for (int i = 0; i < global_wall_count_; ++i)
        index_of.emplace(sorted[i], i);
    std::vector<Vec3> points(global_wall_count_);
    std::vector<int> contributor(global_wall_count_, -1);
    gather_order_.clear();
    std::size_t position = 0;
    for (int rank = 0; rank < communicator_.size(); ++rank)
        for (int k = 0; k < counts[rank]; ++k, ++position) {
            const int index = index_of.at(all_ids[position]);
            if (contributor[index] >= 0) continue; // listed by a lower rank already
            contributor[index] = rank;
            points[index] = {all_coordinates[3 * position], all_coordinates[3 * position + 1],
                             all_coordinates[3 * position + 2]};
            gather_order_.push_back(index);
        }
    wall_global_index_.clear();
    contributed_.clear();
    node_wall_index_.assign(mesh.node_count(), -1);
    for (std::size_t slot = 0; slot < wall_nodes_.size(); ++slot) {
        const int index = index_of.at(mesh.node_global_ids[wall_nodes_[slot]]);
        wall_global_index_.push_back(index);
        if (contributor[index] == communicator_.rank()) contributed_.push_back(int(slot));
    }
    // Ghost-side nodes that are wall nodes of another rank get the exact value too.
    for (Index n = 0; n < mesh.node_count(); ++n) {
        const auto it = index_of.find(mesh.node_global_ids[n]);
        if (it != index_of.end()) node_wall_index_[n] = it->second;
    }
    // Blending factor from the distance to the wall.
    const PointGrid grid(points, settings_.blend_outer_m);
    blend_.assign(mesh.node_count(), 0.0);
    wall_distance_.assign(mesh.node_count(), 0.0);
    for (Index n = 0; n < mesh.node_count(); ++n) {
        wall_distance_[n] = grid.nearest_distance(initial_[n], settings_.blend_outer_m);
        blend_[n] = smooth_blend_factor(wall_distance_[n], settings_.blend_inner_m,
                                        settings_.blend_outer_m);
    }
    rbf_ = std::make_unique<RbfInterpolation>(std::move(points), settings_.rbf);
}

std::vector<Vec3> MeshMotion::gather_wall_displacements(std::span<const Vec3> local) const {
    std::vector<double> mine;
    for (int slot : contributed_)
        mine.insert(mine.end(), {local[slot].x, local[slot].y, local[slot].z});
    const auto all = communicator_.all_gather(mine);
    std::vector<Vec3> result(global_wall_count_);
    for (std::size_t k = 0; k < gather_order_.size(); ++k)
        result[gather_order_[k]] = {all[3 * k], all[3 * k + 1], all[3 * k + 2]};
    return result;
}

MotionReport MeshMotion::update(double time, std::span<const Vec3> wall_displacements) {
    if (wall_displacements.size() != wall_nodes_.size())
        throw Error("mesh motion: " + std::to_string(wall_displacements.size()) +
                    " wall displacements for " + std::to_string(wall_nodes_.size()) +
                    " wall nodes");
    MotionReport report;
    auto start = Clock::now();
    const std::vector<Vec3> wall = gather_wall_displacements(wall_displacements);
    if (!rbf_->has_selection()) {
        const SelectionReport selection = rbf_->select(wall);
        report.selection_iterations = selection.iterations;
        report.reselected = true;
        report.max_wall_error = selection.max_error;
        report.seconds_selection = seconds_since(start);
    } else {
        report.max_wall_error = rbf_->resolve(wall);
        report.seconds_solve = seconds_since(start);
        if (report.max_wall_error > settings_.rbf.tolerance) {
            if (communicator_.is_root())
                std::printf(
                    "mesh motion: t = %.6g s: wall error %.3e of the support set exceeds %.1e, "
                    "re-selecting support points\n",
                    time, report.max_wall_error, settings_.rbf.tolerance);
            start = Clock::now();
            const SelectionReport selection = rbf_->select(wall);
            report.selection_iterations = selection.iterations;
            report.reselected = true;
            report.max_wall_error = selection.max_error;
            report.seconds_selection = seconds_since(start);
        }
    }
    report.support_points = rbf_->support_count();
    report.levels = rbf_->level_count();
    start = Clock::now();
    previous_displacements_ = displacements_;
    displacements_ = volume_displacements(wall);
    report.seconds_evaluation = seconds_since(start);
    place(time, report);
    return report;
}

std::vector<SelectionReport>
MeshMotion::set_modal_fields(const std::vector<std::vector<Vec3>>& wall_shapes,
                             const ComponentState* saved) {
    // One greedy selection per mode (a support set selected for one mode shape leaves 1e-2
    // errors on the others, measured on the missile, so none is shared). The modes are
    // dealt out to the ranks: rank r selects modes r, r + P, ... and broadcasts each
    // solution; every rank then evaluates its own nodes with the same coefficients.
    const int modes = int(wall_shapes.size()), ranks = communicator_.size();
    std::vector<std::vector<Vec3>> walls;
    for (const std::vector<Vec3>& shape : wall_shapes) {
        if (shape.size() != wall_nodes_.size())
            throw Error("mesh motion: a mode shape of " + std::to_string(shape.size()) +
                        " wall displacements for " + std::to_string(wall_nodes_.size()) +
                        " wall nodes");
        walls.push_back(gather_wall_displacements(shape));
    }
    morph_key_ = morph_fingerprint(walls, settings_.rbf);
    modal_solutions_.assign(modes, {});
    modal_fields_.assign(modes, {});
    // Every rank holds the same saved state and the same walls; agreed all the same, as
    // the selections below are collective.
    const bool restored = saved && restore_solutions(*saved, morph_key_, modal_solutions_);
    morph_restored_ = communicator_.max(restored ? 0.0 : 1.0) == 0.0;
    for (int round = 0; round < modes && !morph_restored_; round += ranks) {
        RbfSolution mine;
        const int own = round + communicator_.rank();
        if (own < modes) mine = rbf_->solution(rbf_->select(walls[own]));
        for (int owner = 0; owner < ranks && round + owner < modes; ++owner) {
            RbfSolution& solution = modal_solutions_[round + owner];
            if (owner == communicator_.rank()) solution = mine;
            std::vector<double> report = {double(mine.report.iterations),
                                          double(mine.report.support_points),
                                          double(mine.report.levels), mine.report.max_error};
            communicator_.broadcast(solution.values, owner);
            communicator_.broadcast(report, owner);
            solution.report = {int(report[0]), int(report[1]), int(report[2]), report[3]};
        }
    }
    std::vector<SelectionReport> reports(modes);
    for (int j = 0; j < modes; ++j) {
        rbf_->set_solution(modal_solutions_[j]);
        modal_fields_[j] = volume_displacements(walls[j]);
        reports[j] = modal_solutions_[j].report;
    }
    return reports;
}

ComponentState MeshMotion::save_modal_morph() const {
    ComponentState state;
    state.put("fingerprint", morph_key_);
    for (std::size_t j = 0; j < modal_solutions_.size(); ++j) {
        const RbfSolution& solution = modal_solutions_[j];
        state.put("mode_" + std::to_string(j + 1), solution.values);
        state.put("selection_" + std::to_string(j + 1),
                  {double(solution.report.iterations), double(solution.report.support_points),
                   double(solution.report.levels), solution.report.max_error});
    }
    return state;
}

MotionReport MeshMotion::update_modal(double time, std::span<const double> eta) {
    if (eta.size() != modal_fields_.size())
        throw Error("mesh motion: " + std::to_string(eta.size()) + " modal coordinates for " +
                    std::to_string(modal_fields_.size()) + " modal fields");
    MotionReport report;
    const auto start = Clock::now();
    previous_displacements_ = displacements_;
    const Index nodes = distributed_.mesh.node_count();
    displacements_.assign(nodes, Vec3{});
    for (std::size_t j = 0; j < modal_fields_.size(); ++j) {
        if (eta[j] == 0.0) continue;
        const std::vector<Vec3>& field = modal_fields_[j];
        for (Index n = 0; n < nodes; ++n)
            displacements_[n] += field[n] * eta[j];
    }
    report.seconds_evaluation = seconds_since(start);
    place(time, report);
    return report;
}

std::vector<Vec3> MeshMotion::volume_displacements(const std::vector<Vec3>& wall) const {
    const Index nodes = distributed_.mesh.node_count();
    std::vector<Vec3> result(nodes);
    for (Index n = 0; n < nodes; ++n) {
        Vec3 d;
        if (node_wall_index_[n] >= 0)
            d = wall[node_wall_index_[n]];
        else if (!static_node_[n] && blend_[n] > 0.0)
            d = rbf_->evaluate(initial_[n]) * blend_[n];
        if (static_node_[n]) d = Vec3{};
        const Vec3& normal = sliding_normal_[n];
        if (normal.x != 0.0 || normal.y != 0.0 || normal.z != 0.0) d -= normal * dot(d, normal);
        result[n] = d;
    }
    return result;
}

void MeshMotion::place(double time, MotionReport& report) {
    auto start = Clock::now();
    Mesh& mesh = distributed_.mesh;
    const Index nodes = mesh.node_count();
    RigidState rigid;
    if (settings_.rigid) rigid = settings_.rigid(time);
    const Eigen::Matrix3d T = body_to_inertial(rigid.attitude);
    const Eigen::Vector3d omega = body_angular_velocity(rigid.attitude, rigid.rates);
    const Vec3& cg = settings_.centre_of_mass_m;
    const double dt = time - previous_time_;
    std::vector<double> positions(std::size_t(nodes) * 3);
    for (Index n = 0; n < nodes; ++n) {
        const Vec3 body = initial_[n] + displacements_[n];
        const Vec3 x = rigid_position(T, body, cg, rigid.cg_offset_m);
        positions[3 * n] = x.x, positions[3 * n + 1] = x.y, positions[3 * n + 2] = x.z;
        const Eigen::Vector3d relative(body.x - cg.x, body.y - cg.y, body.z - cg.z);
        Eigen::Vector3d rate = Eigen::Vector3d::Zero();
        if (!first_update_ && dt > 0) {
            const Vec3 change = (displacements_[n] - previous_displacements_[n]) * (1.0 / dt);
            rate = Eigen::Vector3d(change.x, change.y, change.z);
        }
        const Eigen::Vector3d v = T * (omega.cross(relative) + rate) + rigid.cg_velocity_m_per_s;
        velocities_[n] = {v.x(), v.y(), v.z()};
    }
    // Owners' values everywhere (they are computed identically; this makes it certain).
    distributed_.node_halo.exchange(positions, 3);
    for (Index n = 0; n < nodes; ++n)
        mesh.nodes[n] = {positions[3 * n], positions[3 * n + 1], positions[3 * n + 2]};
    report.seconds_evaluation += seconds_since(start);
    previous_time_ = time;
    first_update_ = false;

    start = Clock::now();
    compute_geometry(mesh);
    check_quality(report);
    report.seconds_geometry = seconds_since(start);
}

void MeshMotion::check_quality(MotionReport& report) {
    const Mesh& mesh = distributed_.mesh;
    double min_volume = std::numeric_limits<double>::max(),
           min_ratio = std::numeric_limits<double>::max();
    Index worst = 0;
    for (Index c = 0; c < mesh.owned_cell_count; ++c) {
        const double ratio = mesh.cell_volume[c] / initial_volume_[c];
        min_volume = std::min(min_volume, mesh.cell_volume[c]);
        if (ratio < min_ratio) min_ratio = ratio, worst = c;
    }
    const std::vector<double> mine{
        min_ratio,
        min_volume,
        double(mesh.cell_global_ids.empty() ? worst : mesh.cell_global_ids[worst]),
        mesh.cell_centroid[worst].x,
        mesh.cell_centroid[worst].y,
        mesh.cell_centroid[worst].z};
    const auto all = communicator_.all_gather(mine);
    std::size_t best = 0;
    double global_min_volume = std::numeric_limits<double>::max();
    for (std::size_t r = 0; r < all.size() / 6; ++r) {
        if (all[6 * r] < all[6 * best]) best = r;
        global_min_volume = std::min(global_min_volume, all[6 * r + 1]);
    }
    report.min_volume_ratio = all[6 * best];
    report.min_volume_m3 = global_min_volume;
    report.worst_cell = GlobalIndex(all[6 * best + 2]);
    report.worst_location = {all[6 * best + 3], all[6 * best + 4], all[6 * best + 5]};
    if (report.min_volume_ratio > settings_.min_volume_ratio && report.min_volume_m3 > 0.0) return;
    if (on_invalid_mesh) on_invalid_mesh(report);
    char message[320];
    std::snprintf(
        message, sizeof message,
        "mesh motion produced an invalid cell: cell %lld at (%.4f, %.4f, %.4f) m has %.3e of its "
        "initial "
        "volume (minimum volume %.3e m^3); reduce the deformation or enlarge the support radius",
        (long long)report.worst_cell + 1, report.worst_location.x, report.worst_location.y,
        report.worst_location.z, report.min_volume_ratio, report.min_volume_m3);
    throw InvalidMeshError(message, report);
}

} // namespace spinflex
