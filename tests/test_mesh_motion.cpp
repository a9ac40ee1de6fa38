// Mesh motion on 1 or 2 ranks: RBF interpolation and greedy selection, rigid rotation,
// the missile bent by its first bending mode and the AGARD wing twisted by its first
// torsion mode, constraints, invalid meshes, and 1-rank versus 2-rank node positions.
#include "core/constants.hpp"
#include "io/hdf5_file.hpp"
#include "mesh/readers/mesh_reader.hpp"
#include "motion/mesh_motion.hpp"
#include "mpi_test_support.hpp"
#include "structure/structure_config.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

using namespace spinflex;
using spinflex::test::output_dir;
using spinflex::test::world;

namespace {

std::string case_file(const std::string& name) {
    return std::string(SPINFLEX_SOURCE_DIR) + "/cases/" + name;
}

// Wall displacement of mode `mode` scaled so that the largest wall displacement is `amplitude`.
std::vector<Vec3> mode_on_wall(const MeshMotion& motion, const Mesh& mesh,
                               const ModeShapeField& shapes, int mode, double amplitude) {
    std::vector<Vec3> d;
    double largest = 0.0;
    for (Index n : motion.wall_nodes()) {
        // The part a node belongs to: the first wall marker of a boundary face using it.
        std::string part = "wall";
        for (Index f = mesh.interior_face_count; f < mesh.face_count(); ++f) {
            const auto face = mesh.nodes_of_face(f);
            if (std::find(face.begin(), face.end(), n) != face.end() &&
                mesh.marker_names[mesh.face_marker[f]].rfind("wall", 0) == 0) {
                part = mesh.marker_names[mesh.face_marker[f]];
                break;
            }
        }
        d.push_back(shapes.displacement(mode, motion.initial_positions()[n], part));
        largest = std::max(largest, norm(d.back()));
    }
    largest = world().max(largest);
    for (Vec3& v : d)
        v *= amplitude / largest;
    return d;
}

std::shared_ptr<const BeamModel> missile_beam() {
    return read_structure_config(case_file("missile/structure.yaml")).beam;
}

std::vector<Vec3> wall_points_of(const Mesh& mesh) {
    std::vector<Index> nodes;
    for (Index f = mesh.interior_face_count; f < mesh.face_count(); ++f)
        if (mesh.marker_names[mesh.face_marker[f]].rfind("wall", 0) == 0)
            for (Index n : mesh.nodes_of_face(f))
                nodes.push_back(n);
    std::sort(nodes.begin(), nodes.end());
    nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
    std::vector<Vec3> points;
    for (Index n : nodes)
        points.push_back(mesh.nodes[n]);
    return points;
}

} // namespace

TEST(RbfInterpolation, ReproducesTheDisplacementAtSupportPointsAndMeetsTheTolerance) {
    if (!world().is_root()) return; // serial algorithm
    const Mesh mesh = read_mesh(test::mesh("missile_coarse.msh"));
    const std::vector<Vec3> wall = wall_points_of(mesh);
    const auto beam = missile_beam();
    std::vector<Vec3> d;
    for (const Vec3& x : wall)
        d.push_back(beam->displacement(0, x, "wall_body") * 2.5);
    RbfSettings settings;
    settings.max_levels = 1;
    settings.double_edge = false;
    RbfInterpolation rbf(wall, settings);
    const SelectionReport report = rbf.select(d);
    double largest = 0.0;
    for (const Vec3& v : d)
        largest = std::max(largest, norm(v));
    for (int index : rbf.support_indices(0))
        EXPECT_LT(norm(rbf.evaluate(wall[index]) - d[index]), 1e-10 * largest);
    for (std::size_t i = 0; i < wall.size(); ++i) {
        ASSERT_LE(norm(rbf.evaluate(wall[i]) - d[i]), settings.tolerance * largest * (1 + 1e-12))
            << i;
        ASSERT_LT(norm(rbf.evaluate(wall[i]) - rbf.wall_value(int(i))), 1e-12 * largest);
    }
    EXPECT_LE(report.max_error, settings.tolerance);
    std::printf("[ info ] plain greedy, first missile mode: %d support points of %zu wall nodes "
                "(%.1f %%), %d iterations\n",
                report.support_points, wall.size(), 100.0 * report.support_points / wall.size(),
                report.iterations);
    EXPECT_LT(report.support_points, int(wall.size() / 10));
}

TEST(RbfInterpolation, DoubleEdgeNeedsFewerIterationsThanPlainGreedy) {
    if (!world().is_root()) return;
    const Mesh mesh = read_mesh(test::mesh("missile_coarse.msh"));
    const std::vector<Vec3> wall = wall_points_of(mesh);
    const auto beam = missile_beam();
    std::vector<Vec3> d;
    for (const Vec3& x : wall)
        d.push_back(beam->displacement(0, x, "wall_body"));
    RbfSettings plain;
    plain.double_edge = false;
    RbfSettings double_edge = plain;
    double_edge.double_edge = true;
    RbfInterpolation a(wall, plain), b(wall, double_edge);
    const SelectionReport ra = a.select(d), rb = b.select(d);
    std::printf("[ info ] first missile mode, tol 1e-3: plain %d iterations (%d points, %d "
                "levels), double-edge %d "
                "iterations (%d points, %d levels)\n",
                ra.iterations, ra.support_points, ra.levels, rb.iterations, rb.support_points,
                rb.levels);
    EXPECT_LT(rb.iterations, ra.iterations);
    EXPECT_LE(rb.max_error, 1e-3);
    EXPECT_LE(ra.max_error, 1e-3);
}

TEST(RbfInterpolation, AllBasesInterpolateASmoothField) {
    if (!world().is_root()) return;
    const Mesh mesh = read_mesh(test::mesh("mixed_box.msh"));
    std::vector<Vec3> points;
    for (const Vec3& x : mesh.nodes)
        points.push_back(x);
    std::vector<Vec3> d;
    for (const Vec3& x : points)
        d.push_back({0.01 * std::sin(x.x), 0.02 * x.y * x.z, -0.01 * x.x * x.x});
    for (RbfBasis basis : {RbfBasis::wendland_c0, RbfBasis::wendland_c2, RbfBasis::wendland_c4,
                           RbfBasis::thin_plate_spline}) {
        RbfSettings settings;
        settings.basis = basis;
        settings.support_radius_m = 2.0;
        settings.tolerance = 1e-4;
        RbfInterpolation rbf(points, settings);
        const SelectionReport report = rbf.select(d);
        EXPECT_LE(report.max_error, 1e-4) << name(basis);
        for (std::size_t i = 0; i < points.size(); ++i)
            ASSERT_LE(norm(rbf.evaluate(points[i]) - d[i]), 1.0001e-4 * 0.09)
                << name(basis) << " " << i;
    }
}

TEST(MeshMotion, RigidRotationKeepsVolumesAndGivesRigidVelocities) {
    DistributedMesh distributed = distribute_mesh(world(), test::mesh("missile_coarse.msh"));
    const std::vector<double> volumes = distributed.mesh.cell_volume;
    MeshMotionSettings settings;
    settings.centre_of_mass_m = {2.4, 0.0, 0.0};
    settings.rigid = constant_spin(31.3, Attitude{0.0, 2.07 * constants::pi / 180, 0.0});
    MeshMotion motion(world(), distributed, settings);
    const std::vector<Vec3> zero(motion.wall_nodes().size());
    for (double t : {0.0, 2e-4, 0.05, 0.1}) {
        const MotionReport report = motion.update(t, zero);
        for (Index c = 0; c < distributed.mesh.cell_count(); ++c)
            ASSERT_NEAR(distributed.mesh.cell_volume[c], volumes[c], 1e-12 * volumes[c]) << c;
        EXPECT_NEAR(report.min_volume_ratio, 1.0, 1e-12);
    }
    // Velocity omega_inertial x (r - r_cg) with omega_inertial = T (31.3, 0, 0).
    const Eigen::Matrix3d T =
        body_to_inertial(Attitude{31.3 * 0.1, 2.07 * constants::pi / 180, 0.0});
    const Eigen::Vector3d omega = T * Eigen::Vector3d(31.3, 0, 0);
    for (Index n = 0; n < distributed.mesh.node_count(); ++n) {
        const Vec3& r = distributed.mesh.nodes[n];
        const Eigen::Vector3d expected = omega.cross(Eigen::Vector3d(r.x - 2.4, r.y, r.z));
        const Vec3& v = motion.node_velocities()[n];
        ASSERT_LT((Eigen::Vector3d(v.x, v.y, v.z) - expected).norm(),
                  1e-10 * (1.0 + expected.norm()))
            << n;
    }
}

TEST(MeshMotion, MissileBentByItsFirstModeStaysValidAndMatchesSerial) {
    DistributedMesh distributed = distribute_mesh(world(), test::mesh("missile_coarse.msh"));
    MeshMotionSettings settings;
    settings.centre_of_mass_m = {2.4, 0.0, 0.0};
    MeshMotion motion(world(), distributed, settings);
    const auto beam = missile_beam();
    const std::vector<Vec3> d = mode_on_wall(motion, distributed.mesh, *beam, 0, 0.3);
    const MotionReport report = motion.update(0.0, d);
    if (world().is_root())
        std::printf("[ info ] missile, first mode, 0.3 m tip: %d support points, %d levels, wall "
                    "error %.2e, min volume "
                    "ratio %.3f at (%.2f, %.2f, %.2f); selection %.3f s, evaluation %.3f s\n",
                    report.support_points, report.levels, report.max_wall_error,
                    report.min_volume_ratio, report.worst_location.x, report.worst_location.y,
                    report.worst_location.z, report.seconds_selection, report.seconds_evaluation);
    EXPECT_GT(report.min_volume_ratio, 0.0);
    EXPECT_GT(report.min_volume_m3, 0.0);
    EXPECT_LE(report.max_wall_error, 1e-3);
    const Mesh& mesh = distributed.mesh;
    // Wall nodes are moved exactly; far-field nodes stay.
    for (std::size_t slot = 0; slot < motion.wall_nodes().size(); ++slot) {
        const Index n = motion.wall_nodes()[slot];
        ASSERT_LT(norm(mesh.nodes[n] - (motion.initial_positions()[n] + d[slot])), 1e-15);
    }
    // (to round-off of x0 - r_cg + r_cg)
    for (Index f = mesh.interior_face_count; f < mesh.face_count(); ++f) {
        if (mesh.marker_names[mesh.face_marker[f]] != "farfield") continue;
        for (Index n : mesh.nodes_of_face(f))
            ASSERT_LT(norm(mesh.nodes[n] - motion.initial_positions()[n]), 1e-14);
    }
    // Halo nodes carry exactly their owners' positions.
    std::vector<double> positions(std::size_t(mesh.node_count()) * 3);
    for (Index n = 0; n < mesh.node_count(); ++n)
        positions[3 * n] = mesh.nodes[n].x, positions[3 * n + 1] = mesh.nodes[n].y,
                      positions[3 * n + 2] = mesh.nodes[n].z;
    std::vector<double> exchanged = positions;
    distributed.node_halo.exchange(exchanged, 3);
    EXPECT_EQ(exchanged, positions);
    // The same positions as the 1-rank run, bit for bit (ctest runs it first).
    std::vector<std::int64_t> rows;
    std::vector<double> owned;
    for (Index n = 0; n < mesh.node_count(); ++n) {
        if (mesh.node_owner_rank[n] != world().rank()) continue;
        rows.push_back(mesh.node_global_ids[n]);
        owned.insert(owned.end(), {mesh.nodes[n].x, mesh.nodes[n].y, mesh.nodes[n].z});
    }
    const std::string path = output_dir() + "/motion_" + std::to_string(world().size()) + ".h5";
    {
        Hdf5File file(path, Hdf5Mode::create, true);
        file.write_rows<double>("/nodes", std::size_t(distributed.global_node_count), 3, rows,
                                owned);
    }
    world().barrier();
    if (world().size() > 1 && world().is_root()) {
        const std::string serial = output_dir() + "/motion_1.h5";
        ASSERT_TRUE(std::filesystem::exists(serial)) << "run the 1-rank test first";
        EXPECT_EQ(Hdf5File(serial, Hdf5Mode::read).read<double>("/nodes"),
                  Hdf5File(path, Hdf5Mode::read).read<double>("/nodes"));
    }
}

TEST(MeshMotion, SupportSetIsReusedUntilItsErrorExceedsTheTolerance) {
    DistributedMesh distributed = distribute_mesh(world(), test::mesh("missile_coarse.msh"));
    MeshMotion motion(world(), distributed, MeshMotionSettings{});
    const auto beam = missile_beam();
    const std::vector<Vec3> mode1 = mode_on_wall(motion, distributed.mesh, *beam, 0, 0.1);
    const std::vector<Vec3> mode2 = mode_on_wall(motion, distributed.mesh, *beam, 2, 0.1);
    EXPECT_TRUE(motion.update(0.0, mode1).reselected);
    std::vector<Vec3> scaled = mode1;
    for (Vec3& v : scaled)
        v *= 0.5;
    const MotionReport same_shape = motion.update(1e-3, scaled); // same shape, other amplitude
    EXPECT_FALSE(same_shape.reselected);
    EXPECT_LE(same_shape.max_wall_error, 1e-3);
    const MotionReport other_shape = motion.update(2e-3, mode2); // second bending: new points
    EXPECT_TRUE(other_shape.reselected);
    EXPECT_LE(other_shape.max_wall_error, 1e-3);
}

TEST(MeshMotion, SavedModalMorphsGiveTheSameMeshWithoutSelectingAndOnlyForTheirInputs) {
    const auto beam = missile_beam();
    auto morphed = [&](const ComponentState* saved, double scale, double tolerance,
                       ComponentState* save, bool* restored) {
        DistributedMesh distributed = distribute_mesh(world(), test::mesh("missile_coarse.msh"));
        MeshMotionSettings settings;
        settings.rbf.tolerance = tolerance;
        MeshMotion motion(world(), distributed, settings);
        std::vector<std::vector<Vec3>> shapes{
            mode_on_wall(motion, distributed.mesh, *beam, 0, 0.1 * scale),
            mode_on_wall(motion, distributed.mesh, *beam, 2, 0.1)};
        const auto reports = motion.set_modal_fields(shapes, saved);
        if (save) *save = motion.save_modal_morph();
        *restored = motion.modal_morph_restored();
        EXPECT_EQ(reports.size(), 2u);
        motion.update_modal(0.0, std::vector<double>{0.7, -0.4});
        return distributed.mesh.nodes;
    };
    ComponentState saved;
    bool restored = true;
    const std::vector<Vec3> selected = morphed(nullptr, 1.0, 1e-2, &saved, &restored);
    EXPECT_FALSE(restored);
    ASSERT_EQ(saved.get("morph", "fingerprint").size(), 2u);
    EXPECT_GT(saved.get("morph", "mode_2").size(), 10u);
    // The saved morphs: no selection, the same node positions bit for bit.
    const std::vector<Vec3> again = morphed(&saved, 1.0, 1e-2, nullptr, &restored);
    EXPECT_TRUE(restored);
    ASSERT_EQ(again.size(), selected.size());
    for (std::size_t n = 0; n < again.size(); ++n)
        ASSERT_EQ(norm(again[n] - selected[n]), 0.0) << "node " << n;
    // Another mode shape, or another RBF setting: the saved morphs are not used.
    morphed(&saved, 0.5, 1e-2, nullptr, &restored);
    EXPECT_FALSE(restored);
    morphed(&saved, 1.0, 2e-2, nullptr, &restored);
    EXPECT_FALSE(restored);
    ComponentState truncated = saved;
    truncated.values.erase("mode_2");
    morphed(&truncated, 1.0, 1e-2, nullptr, &restored);
    EXPECT_FALSE(restored);
}

TEST(MeshMotion, AgardWingTwistedByItsFirstTorsionModeStaysValid) {
    DistributedMesh distributed = distribute_mesh(world(), test::mesh("agard445_coarse.msh"));
    MeshMotionSettings settings;
    settings.rbf.support_radius_m = 1.0;
    MeshMotion motion(world(), distributed, settings);
    const StructureCase wing = read_structure_config(case_file("agard445/structure.yaml"));
    // Mode 2 is the first torsion mode; 5 % of the tip chord at the tip.
    const std::vector<Vec3> d =
        mode_on_wall(motion, distributed.mesh, *wing.shapes, 1, 0.05 * 0.3682);
    const MotionReport report = motion.update(0.0, d);
    if (world().is_root())
        std::printf("[ info ] AGARD first torsion, 5 %% tip chord: %d support points, min volume "
                    "ratio %.3f\n",
                    report.support_points, report.min_volume_ratio);
    EXPECT_GT(report.min_volume_ratio, 0.0);
    // Sliding symmetry plane: no displacement normal to y = 0.
    const Mesh& mesh = distributed.mesh;
    for (Index f = mesh.interior_face_count; f < mesh.face_count(); ++f) {
        if (mesh.marker_names[mesh.face_marker[f]] != "symmetry") continue;
        for (Index n : mesh.nodes_of_face(f))
            ASSERT_LT(std::abs(mesh.nodes[n].y), 1e-15);
    }
}

TEST(MeshMotion, CollapsedCellStopsWithTheWorstCellAndCallsTheCheckpointHook) {
    DistributedMesh distributed = distribute_mesh(world(), test::mesh("missile_coarse.msh"));
    // A 3 m nose deflection cannot fit between the nose and the far field 0.5 m ahead.
    MeshMotion motion(world(), distributed, MeshMotionSettings{});
    bool hook_called = false;
    motion.on_invalid_mesh = [&](const MotionReport&) { hook_called = true; };
    const std::vector<Vec3> d = mode_on_wall(motion, distributed.mesh, *missile_beam(), 0, 3.0);
    try {
        motion.update(0.0, d);
        ADD_FAILURE() << "an invalid mesh was accepted";
    } catch (const InvalidMeshError& error) {
        EXPECT_NE(std::string(error.what()).find("invalid cell: cell"), std::string::npos)
            << error.what();
        EXPECT_LE(error.report().min_volume_ratio, 0.0);
    }
    EXPECT_TRUE(hook_called);
}
