// Distributed mesh on 1 or 2 ranks: ownership, volumes, halo exchange of cell and
// node fields, pre-partitioned file round trip, and parallel HDF5 output compared
// with the serial mesh and with the file a 1-rank run wrote; split_mesh's ghosts against
// their definition and the faces-only build against the complete one; Anderson acceleration
// split over the ranks against one rank.
#include "core/collective_error.hpp"
#include "core/error.hpp"
#include "flow/linear/anderson.hpp"
#include "io/checkpoint.hpp"
#include "io/field_writer.hpp"
#include "io/hdf5_file.hpp"
#include "io/time_history.hpp"
#include "mesh/quality.hpp"
#include "mesh/readers/mesh_reader.hpp"
#include "mpi_test_support.hpp"
#include "partition/partition_file.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <numeric>

using namespace spinflex;
using spinflex::test::output_dir;
using spinflex::test::world;

namespace {

const char* mesh_name = "missile_coarse.msh";

} // namespace

TEST(DistributedMesh, EveryCellIsOwnedOnceAndVolumesAddUp) {
    const DistributedMesh distributed = distribute_mesh(world(), test::mesh(mesh_name));
    const Mesh& mesh = distributed.mesh;
    std::vector<std::int64_t> owned(mesh.cell_global_ids.begin(),
                                    mesh.cell_global_ids.begin() + mesh.owned_cell_count);
    auto all = world().all_gather(owned);
    std::sort(all.begin(), all.end());
    ASSERT_EQ(std::int64_t(all.size()), distributed.global_cell_count);
    for (std::size_t i = 0; i < all.size(); ++i)
        ASSERT_EQ(all[i], std::int64_t(i));

    const Mesh serial = read_mesh(test::mesh(mesh_name));
    const double serial_volume = assess(serial).total_volume;
    const double volume = world().sum(assess(mesh).total_volume);
    EXPECT_NEAR(volume, serial_volume, 1e-12 * serial_volume);
    // Each owned cell has the serial cell's volume, to round-off.
    for (Index c = 0; c < mesh.owned_cell_count; ++c) {
        const double reference = serial.cell_volume[mesh.cell_global_ids[c]];
        ASSERT_NEAR(mesh.cell_volume[c], reference, 1e-13 * reference) << c;
    }
    // Boundary faces: owned ones cover every serial boundary face once, with equal areas.
    EXPECT_EQ(world().sum((long long)mesh.boundary_face_count()), serial.boundary_face_count());
    for (const std::string& marker : serial.marker_names) {
        const double area = world().sum(marker_area(mesh, marker));
        EXPECT_NEAR(area, marker_area(serial, marker), 1e-12 * area) << marker;
    }
    if (world().size() > 1) {
        EXPECT_GT(distributed.cell_halo.ghost_count(), 0u);
    }
}

// The owned cells are in reverse Cuthill-McKee order from the most upstream cell (least x
// of the mean of its nodes): the last owned cell is that cell, and along the order the
// cells move upstream on the whole, which the block ILU of a supersonic flow needs.
TEST(DistributedMesh, TheCellOrderRunsAgainstTheStreamwiseAxis) {
    const DistributedMesh distributed = distribute_mesh(world(), test::mesh(mesh_name));
    const Mesh& mesh = distributed.mesh;
    const Index owned = mesh.owned_cell_count;
    ASSERT_GT(owned, 100);
    std::vector<double> x(owned, 0.0);
    for (Index c = 0; c < owned; ++c) {
        const auto nodes = mesh.nodes_of_cell(c);
        for (Index n : nodes)
            x[c] += mesh.nodes[n].x;
        x[c] /= double(nodes.size());
    }
    EXPECT_EQ(x[owned - 1], *std::min_element(x.begin(), x.end()));
    // The first tenth of the order lies downstream of the last tenth (on the whole: a part
    // cut obliquely by METIS spreads its first levels along the cut).
    const Index tenth = owned / 10;
    double first = 0.0, last = 0.0;
    for (Index c = 0; c < tenth; ++c)
        first += x[c], last += x[owned - 1 - c];
    const auto [least, most] = std::minmax_element(x.begin(), x.end());
    first /= double(tenth), last /= double(tenth);
    std::printf("[ info ] rank %d: x from %.3f to %.3f m; mean x of the first tenth of the "
                "order %.3f m, of the last %.3f m\n",
                world().rank(), *least, *most, first, last);
    EXPECT_GT(first, last);
}

TEST(DistributedMesh, HaloExchangeDeliversTheOwnersValues) {
    const DistributedMesh distributed = distribute_mesh(world(), test::mesh(mesh_name));
    const Mesh& mesh = distributed.mesh;
    constexpr int components = 3;
    std::vector<double> cells(std::size_t(mesh.cell_count()) * components, -1.0);
    for (Index c = 0; c < mesh.owned_cell_count; ++c)
        for (int k = 0; k < components; ++k)
            cells[c * components + k] = double(mesh.cell_global_ids[c]) * (k + 1);
    distributed.cell_halo.exchange(cells, components);
    for (Index c = 0; c < mesh.cell_count(); ++c)
        for (int k = 0; k < components; ++k)
            ASSERT_EQ(cells[c * components + k], double(mesh.cell_global_ids[c]) * (k + 1))
                << "cell " << c;

    std::vector<double> nodes(mesh.node_count(), -1.0);
    for (Index n = 0; n < mesh.node_count(); ++n)
        if (mesh.node_owner_rank[n] == world().rank()) nodes[n] = double(mesh.node_global_ids[n]);
    distributed.node_halo.exchange(nodes, 1);
    for (Index n = 0; n < mesh.node_count(); ++n)
        ASSERT_EQ(nodes[n], double(mesh.node_global_ids[n])) << n;
    // Exchanges are reusable: a second one with other values works too.
    for (double& value : cells)
        value = -value;
    distributed.cell_halo.exchange(cells, components);
    for (Index c = mesh.owned_cell_count; c < mesh.cell_count(); ++c)
        ASSERT_EQ(cells[c * components], -double(mesh.cell_global_ids[c]));
}

TEST(SplitMesh, GhostsAreTheOtherPartsCellsSharingANodeWithAnOwnedCell) {
    // The definition, by brute force over every owned cell's nodes' cells, against the
    // parts split_mesh cuts (which looks at the interface nodes only), on a hybrid mesh
    // in 4 parts.
    const Mesh mesh = read_mesh(test::mesh("mixed_box.msh"));
    const int parts = 4;
    const std::vector<int> cell_part = partition_cells(mesh, parts);
    const std::vector<PartData> split = split_mesh(mesh, cell_part, parts);
    for (int p = 0; p < parts; ++p) {
        std::vector<std::int64_t> expected;
        for (Index c = 0; c < mesh.cell_count(); ++c) {
            if (cell_part[c] != p) continue;
            for (Index node : mesh.nodes_of_cell(c))
                for (Index k = mesh.node_cell_offsets[node]; k < mesh.node_cell_offsets[node + 1];
                     ++k)
                    if (cell_part[mesh.node_cells[k]] != p) expected.push_back(mesh.node_cells[k]);
        }
        std::sort(expected.begin(), expected.end());
        expected.erase(std::unique(expected.begin(), expected.end()), expected.end());
        const PartData& part = split[p];
        const std::vector<std::int64_t> ghosts(part.cell_global_ids.begin() + part.owned_cell_count,
                                               part.cell_global_ids.end());
        EXPECT_FALSE(ghosts.empty()) << "part " << p;
        EXPECT_EQ(ghosts, expected) << "part " << p;
    }
}

TEST(Mesh, AFacesOnlyBuildGivesTheFacesOfTheCompleteOne) {
    // make_distributed_mesh orders a part's owned cells from a faces-only build and then
    // builds the part completely in that order: the order is the same as from a complete
    // first build only if both give the same faces in the same order.
    const Mesh complete = read_mesh(test::mesh("mixed_box.msh"));
    Mesh faces;
    faces.nodes = complete.nodes;
    faces.cell_types = complete.cell_types;
    faces.cell_node_offsets = complete.cell_node_offsets;
    faces.cell_nodes = complete.cell_nodes;
    faces.marker_names = complete.marker_names;
    std::vector<Index> offsets{0}, nodes, markers;
    for (Index f = complete.interior_face_count; f < complete.face_count(); ++f) {
        for (Index node : complete.nodes_of_face(f))
            nodes.push_back(node);
        offsets.push_back(Index(nodes.size()));
        markers.push_back(complete.face_marker[f]);
    }
    build_connectivity(faces, offsets, nodes, markers, "test", Connectivity::faces_only);
    EXPECT_EQ(faces.interior_face_count, complete.interior_face_count);
    EXPECT_EQ(faces.face_owner, complete.face_owner);
    EXPECT_EQ(faces.face_neighbour, complete.face_neighbour);
    EXPECT_EQ(faces.face_marker, complete.face_marker);
    EXPECT_TRUE(faces.cell_volume.empty()) << "no geometry in a faces-only build";
}

TEST(PartitionFile, RoundTripEqualsOnTheFlyPartitioning) {
    const std::string path = output_dir() + "/partition_" + std::to_string(world().size()) + ".h5";
    if (world().is_root()) {
        const Mesh mesh = read_mesh(test::mesh(mesh_name));
        PartitionReport report;
        const auto parts = partition_cells(mesh, world().size(), &report);
        write_partition_file(path, split_mesh(mesh, parts, world().size()), report, mesh_name);
    }
    world().barrier();
    const DistributedMesh from_file = read_partition_file(world(), path);
    const DistributedMesh on_the_fly = distribute_mesh(world(), test::mesh(mesh_name));
    const Mesh& a = from_file.mesh;
    const Mesh& b = on_the_fly.mesh;
    EXPECT_EQ(a.cell_global_ids, b.cell_global_ids);
    EXPECT_EQ(a.node_global_ids, b.node_global_ids);
    EXPECT_EQ(a.cell_nodes, b.cell_nodes);
    EXPECT_EQ(a.face_owner, b.face_owner);
    EXPECT_EQ(a.face_neighbour, b.face_neighbour);
    EXPECT_EQ(a.boundary_face_global_ids, b.boundary_face_global_ids);
    EXPECT_EQ(a.cell_volume, b.cell_volume); // bit for bit
}

TEST(PartitionFile, WrongNumberOfPartsFailsOnEveryRank) {
    const std::string path =
        output_dir() + "/partition_wrong_" + std::to_string(world().size()) + ".h5";
    if (world().is_root()) {
        const Mesh mesh = read_mesh(test::mesh("mixed_box.msh"));
        const int parts = world().size() + 1;
        write_partition_file(path, split_mesh(mesh, partition_cells(mesh, parts), parts), {},
                             "mixed_box.msh");
    }
    world().barrier();
    EXPECT_THROW(read_partition_file(world(), path), Error);
}

TEST(SolutionOutput, ParallelFileEqualsSerialMeshAndSerialRun) {
    const DistributedMesh distributed = distribute_mesh(world(), test::mesh(mesh_name));
    const Mesh& mesh = distributed.mesh;
    std::vector<double> ids(mesh.cell_count());
    for (Index c = 0; c < mesh.cell_count(); ++c)
        ids[c] = double(mesh.cell_global_ids[c]);
    std::vector<double> pressure(mesh.boundary_face_count());
    for (Index b = 0; b < mesh.boundary_face_count(); ++b)
        pressure[b] = double(mesh.boundary_face_global_ids[b]);
    const std::string path = output_dir() + "/solution_" + std::to_string(world().size()) + ".h5";
    write_solution(world(), distributed, path, {{"volume", mesh.cell_volume, 1}, {"id", ids, 1}},
                   {{"face_id", pressure, 1}}, 0.25);
    if (!world().is_root()) return;

    const Mesh serial = read_mesh(test::mesh(mesh_name));
    Hdf5File file(path, Hdf5Mode::read);
    const auto volume = file.read<double>("/cells/volume");
    const auto id = file.read<double>("/cells/id");
    ASSERT_EQ(volume.size(), std::size_t(serial.cell_count()));
    for (Index c = 0; c < serial.cell_count(); ++c) {
        ASSERT_NEAR(volume[c], serial.cell_volume[c], 1e-13 * serial.cell_volume[c]);
        ASSERT_EQ(id[c], double(c));
    }
    const auto nodes = file.read<double>("/mesh/nodes");
    for (Index n = 0; n < serial.node_count(); ++n) {
        ASSERT_EQ(nodes[3 * n], serial.nodes[n].x);
        ASSERT_EQ(nodes[3 * n + 2], serial.nodes[n].z);
    }
    const auto topology = file.read<std::int64_t>("/mesh/topology");
    std::size_t k = 0;
    for (Index c = 0; c < serial.cell_count(); ++c) {
        ASSERT_EQ(topology[k++], xdmf_code(serial.cell_types[c]));
        for (Index node : serial.nodes_of_cell(c))
            ASSERT_EQ(topology[k++], node);
    }
    ASSERT_EQ(k, topology.size());
    const auto face_id = file.read<double>("/boundary/face_id");
    for (std::size_t b = 0; b < face_id.size(); ++b)
        ASSERT_EQ(face_id[b], double(b));
    // Each boundary face at its global place is the serial mesh's face there (same nodes,
    // same marker): boundary fields such as Cp land on the right faces on any rank count.
    const auto faces = file.read<std::int64_t>("/boundary/topology");
    const auto markers = file.read<double>("/boundary/marker");
    k = 0;
    for (Index b = 0; b < serial.boundary_face_count(); ++b) {
        const Index f = serial.interior_face_count + b;
        const auto expected = serial.nodes_of_face(f);
        ASSERT_EQ(faces[k++], expected.size() == 3 ? 4 : 5) << "face " << b;
        std::vector<std::int64_t> got(faces.begin() + std::ptrdiff_t(k),
                                      faces.begin() + std::ptrdiff_t(k + expected.size()));
        std::vector<std::int64_t> want(expected.begin(), expected.end());
        std::sort(got.begin(), got.end());
        std::sort(want.begin(), want.end());
        ASSERT_EQ(got, want) << "boundary face " << b;
        ASSERT_EQ(markers[b], double(serial.face_marker[f])) << "boundary face " << b;
        k += expected.size();
    }
    EXPECT_TRUE(std::filesystem::exists(xdmf_path_for(path)));
    EXPECT_EQ(file.read_double_attribute("/", "time"), 0.25);

    // Same as the file of the 1-rank run (ctest runs it first, fixture hdf5_serial).
    if (world().size() > 1) {
        const std::string serial_path = output_dir() + "/solution_1.h5";
        ASSERT_TRUE(std::filesystem::exists(serial_path)) << "run the 1-rank test first";
        Hdf5File reference(serial_path, Hdf5Mode::read);
        for (const char* name : {"/mesh/nodes", "/cells/id", "/boundary/face_id"})
            EXPECT_EQ(file.read<double>(name), reference.read<double>(name)) << name;
        EXPECT_EQ(file.read<std::int64_t>("/mesh/topology"),
                  reference.read<std::int64_t>("/mesh/topology"));
        const auto reference_volume = reference.read<double>("/cells/volume");
        for (std::size_t c = 0; c < volume.size(); ++c)
            ASSERT_NEAR(volume[c], reference_volume[c], 1e-13 * reference_volume[c]);
    }
}

TEST(Checkpoint, RestoresOnEveryRankAndNeverLeavesAPartialFile) {
    const DistributedMesh distributed = distribute_mesh(world(), test::mesh("mixed_box.msh"));
    const Mesh& mesh = distributed.mesh;
    std::vector<double> state(std::size_t(mesh.cell_count()) * 5);
    for (Index c = 0; c < mesh.cell_count(); ++c)
        for (int k = 0; k < 5; ++k)
            state[c * 5 + k] = std::sin(double(mesh.cell_global_ids[c]) + k);
    const std::string path = output_dir() + "/checkpoint_" + std::to_string(world().size()) + ".h5";
    // A component's state: rank 0's values are the ones kept (the others' are ignored).
    ComponentStates components;
    components["structure"].put("state", {world().rank() + 1.0, 2.0, 3.0});
    components["structure"].put("released", {1.0});
    const std::vector<double> freestream{1.2, 100.0, 0.0, 5.0, 1e5};
    write_checkpoint(world(), distributed, path, {{"state", state, 5}},
                     {42, 1.5, 0.0, 0, false, 0.0, freestream}, {}, components);
    EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
    CheckpointInfo info;
    const auto restored = read_checkpoint(world(), distributed, path, {"state"}, info);
    EXPECT_EQ(info.step, 42);
    EXPECT_EQ(info.time, 1.5);
    EXPECT_EQ(info.freestream, freestream);
    EXPECT_EQ(restored.at("state"), state); // owned and ghost cells, bit for bit
    const ComponentStates read = read_checkpoint_components(path);
    EXPECT_EQ(read.at("structure").get("structure", "state"), (std::vector<double>{1.0, 2.0, 3.0}));
    EXPECT_EQ(read.at("structure").scalar("structure", "released"), 1.0);
    EXPECT_THROW(read.at("structure").get("structure", "missing"), Error);
}

TEST(Checkpoint, AWriteFailingOnOneRankEndsOnEveryRankAndKeepsThePreviousFile) {
    // A full disk on the last rank in the middle of the write: every rank must throw (a
    // hang here ends the test by its time limit), the previous checkpoint stays complete
    // and no temporary file is left. The same for a solution file.
    const DistributedMesh distributed = distribute_mesh(world(), test::mesh("mixed_box.msh"));
    const Mesh& mesh = distributed.mesh;
    const std::string path = output_dir() + "/failing_" + std::to_string(world().size()) + ".h5";
    std::vector<double> good(std::size_t(mesh.cell_count()) * 5, 1.0),
        bad(std::size_t(mesh.cell_count()) * 5, 2.0);
    CheckpointInfo first, second;
    first.step = 7, first.time = 0.5, second.step = 8, second.time = 0.75;
    write_checkpoint(world(), distributed, path, {{"state", good, 5}}, first);
    const std::string hook = std::to_string(world().size() - 1) + ":2"; // the second dataset
    setenv("SPINFLEX_TEST_FAIL_WRITE", hook.c_str(), 1);
    EXPECT_THROW(write_checkpoint(world(), distributed, path,
                                  {{"state", bad, 5}, {"state_n", bad, 5}}, second),
                 CollectiveError);
    setenv("SPINFLEX_TEST_FAIL_WRITE", (hook + " ").c_str(), 1); // counted anew
    EXPECT_THROW(write_solution(world(), distributed, path + ".solution.h5",
                                {{"volume", mesh.cell_volume, 1}}),
                 CollectiveError);
    unsetenv("SPINFLEX_TEST_FAIL_WRITE");
    world().barrier();
    EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
    EXPECT_FALSE(std::filesystem::exists(path + ".solution.h5"));
    EXPECT_FALSE(std::filesystem::exists(path + ".solution.h5.tmp"));
    CheckpointInfo info;
    const auto restored = read_checkpoint(world(), distributed, path, {"state", "state_n?"}, info);
    EXPECT_EQ(info.step, 7);
    EXPECT_EQ(restored.at("state"), good);
    EXPECT_EQ(restored.count("state_n"), 0u);
}

TEST(TimeHistory, AppendsRowsAndContinuesAfterReopen) {
    if (!world().is_root()) return;
    const std::string path = output_dir() + "/history_" + std::to_string(world().size()) + ".h5";
    {
        Hdf5File file(path, Hdf5Mode::create);
        TimeHistory history(file, "/history/forces", {"time", "cn", "cm"});
        for (int i = 0; i < 300; ++i)
            history.append(std::vector<double>{0.1 * i, 1.0 + i, -double(i)});
    }
    {
        Hdf5File file(path, Hdf5Mode::read_write);
        TimeHistory history(file, "/history/forces", {"time", "cn", "cm"});
        EXPECT_EQ(history.rows(), 300u);
        history.append(std::vector<double>{30.0, 301.0, -300.0});
        EXPECT_THROW(history.append(std::vector<double>{1.0}), Error);
    }
    Hdf5File file(path, Hdf5Mode::read);
    std::size_t columns = 0;
    const auto rows = read_history(file, "/history/forces", columns);
    ASSERT_EQ(columns, 3u);
    ASSERT_EQ(rows.size(), 301u * 3);
    EXPECT_EQ(rows[3 * 300 + 1], 301.0);
    EXPECT_EQ(rows[3 * 150 + 2], -150.0);
}

TEST(Hdf5File, ParallelRowsWrittenInManyPassesReadBackExactly) {
    // Rank r writes rows r, r + P, ... in descending order, three columns each, but not
    // the multiples of 11, which must read back as zero; the passes of 7 values per rank
    // cut rows and blocks at every place a pass boundary can fall.
    const std::size_t global_rows = 1000, columns = 3;
    const std::size_t ranks = std::size_t(world().size()), rank = std::size_t(world().rank());
    std::vector<std::int64_t> rows;
    std::vector<double> values;
    for (std::size_t row = global_rows; row-- > 0;) {
        if (row % ranks != rank || row % 11 == 0) continue;
        rows.push_back(std::int64_t(row));
        for (std::size_t k = 0; k < columns; ++k)
            values.push_back(double(row) * 10.0 + double(k) + 0.25);
    }
    const std::string path =
        output_dir() + "/rows_in_passes_" + std::to_string(world().size()) + ".h5";
    for (std::size_t per_pass : {std::size_t(7), std::size_t(1) << 20}) {
        {
            Hdf5File file(path, Hdf5Mode::create, true);
            file.set_values_per_pass(per_pass);
            file.write_rows<double>("/values", global_rows, columns, rows, values);
        }
        world().barrier();
        if (world().is_root()) {
            const std::vector<double> read = Hdf5File(path, Hdf5Mode::read).read<double>("/values");
            ASSERT_EQ(read.size(), global_rows * columns);
            for (std::size_t row = 0; row < global_rows; ++row)
                for (std::size_t k = 0; k < columns; ++k)
                    ASSERT_EQ(read[row * columns + k],
                              row % 11 == 0 ? 0.0 : double(row) * 10.0 + double(k) + 0.25)
                        << "row " << row << " column " << k << ", " << per_pass << " per pass";
        }
        world().barrier();
    }
}

TEST(Hdf5File, RowRunsLandAtTheirStartsInAnyPassAndInSerialFiles) {
    // Records of 1-4 values, dealt round-robin to the ranks: record j starts where the
    // records before it end and holds 1000 j + k; a record straddles every pass boundary
    // with 7 values per pass.
    const std::size_t records = 300, ranks = std::size_t(world().size());
    std::vector<std::int64_t> starts, offsets{0}, values;
    std::vector<std::int64_t> expected;
    for (std::size_t j = 0; j < records; ++j) {
        const std::size_t length = 1 + j % 4;
        if (j % ranks == std::size_t(world().rank())) {
            starts.push_back(std::int64_t(expected.size()));
            for (std::size_t k = 0; k < length; ++k)
                values.push_back(std::int64_t(1000 * j + k));
            offsets.push_back(std::int64_t(values.size()));
        }
        for (std::size_t k = 0; k < length; ++k)
            expected.push_back(std::int64_t(1000 * j + k));
    }
    const std::string path = output_dir() + "/row_runs_" + std::to_string(world().size()) + ".h5";
    for (std::size_t per_pass : {std::size_t(7), std::size_t(1) << 18}) {
        {
            Hdf5File file(path, Hdf5Mode::create, true);
            file.set_values_per_pass(per_pass);
            file.write_row_runs<std::int64_t>("/topology", expected.size(), starts, offsets,
                                              values);
        }
        world().barrier();
        if (world().is_root()) {
            EXPECT_EQ(Hdf5File(path, Hdf5Mode::read).read<std::int64_t>("/topology"), expected)
                << per_pass << " per pass";
        }
        world().barrier();
    }
    if (world().size() > 1) return;
    const std::string serial = output_dir() + "/row_runs_serial.h5";
    {
        Hdf5File file(serial, Hdf5Mode::create);
        file.write_row_runs<std::int64_t>("/topology", expected.size(), starts, offsets, values);
    }
    EXPECT_EQ(Hdf5File(serial, Hdf5Mode::read).read<std::int64_t>("/topology"), expected);
}

// Anderson acceleration on vectors split over the ranks (its inner products reduced by the
// communicator) against the same iteration on the whole vector on one rank: a separable
// affine map x_i -> lambda_i x_i + c_i, slow modes up to 0.95, 12 accelerated steps of
// depth 3. The two differ only in the order of the sums (bound 1e-12 of the iterate).
TEST(Anderson, SplitOverTheRanksGivesTheOneRankIteration) {
    const Communicator& communicator = world();
    const std::size_t n = 400;
    std::vector<double> lambda(n), c(n);
    for (std::size_t i = 0; i < n; ++i) {
        lambda[i] = 0.95 * std::cos(0.37 * double(i));
        c[i] = 1.0 + 0.5 * std::sin(1.3 * double(i));
    }
    const std::size_t first =
        n * std::size_t(communicator.rank()) / std::size_t(communicator.size());
    const std::size_t last =
        n * std::size_t(communicator.rank() + 1) / std::size_t(communicator.size());
    auto iterate = [&](std::size_t begin, std::size_t end, const SumOverRanks& sum) {
        AndersonAcceleration anderson(3, {2.0}, sum);
        std::vector<double> x(end - begin, 0.0);
        for (int k = 0; k < 12; ++k) {
            std::vector<double> next(x.size());
            for (std::size_t e = 0; e < x.size(); ++e)
                next[e] = lambda[begin + e] * x[e] + c[begin + e];
            anderson.accelerate(x, next);
            x = std::move(next);
        }
        return x;
    };
    const std::vector<double> split =
        iterate(first, last, [&](std::span<double> values) { communicator.sum_in_place(values); });
    const std::vector<double> whole = iterate(0, n, [](std::span<double>) {});
    double largest = 0.0;
    for (std::size_t e = 0; e < split.size(); ++e)
        largest =
            std::max(largest, std::abs(split[e] - whole[first + e]) / std::abs(whole[first + e]));
    largest = communicator.max(largest);
    EXPECT_LT(largest, 1e-12);
    // The iterates moved toward c / (1 - lambda), faster than 12 plain steps: the test
    // compares an acceleration at work.
    double accelerated = 0.0, plain = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
        const double fixed_point = c[i] / (1.0 - lambda[i]);
        accelerated = std::max(accelerated, std::abs(whole[i] - fixed_point));
        plain = std::max(plain, std::abs(fixed_point) * std::pow(std::abs(lambda[i]), 12.0));
    }
    std::printf("12 steps: largest error %.3g accelerated, %.3g plain\n", accelerated, plain);
    EXPECT_LT(accelerated, 0.5 * plain);
}
