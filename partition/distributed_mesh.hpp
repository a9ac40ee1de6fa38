// The distributed mesh: a rank's cells (owned first, then the ghost cells: every cell
// of another rank that shares a node with an owned cell) with the nodes they use, global
// ids, owner ranks and the halo exchanges for cell and node fields.
//
// Ghosts by node, not only by face: the least-squares gradients use all cells sharing a
// node (face neighbours alone give noisy gradients on tetrahedra, with which the
// unlimited second-order scheme amplifies round-off). Gradients are computed on owned
// cells and exchanged (HaloExchange with 3 x components), so every ghost value is
// bit-identical to its owner's and parallel runs match serial ones to round-off.
//
// Two ways in, one result: distribute_mesh (rank 0 reads and partitions at start-up)
// and read_partition_file (each rank reads its part of a file from `spinflex
// partition`). Both go through PartData and make_distributed_mesh.
#pragma once

#include "mesh/mesh.hpp"
#include "parallel/communicator.hpp"
#include "parallel/halo_exchange.hpp"
#include "partition/metis_partitioner.hpp"

#include <string>
#include <vector>

namespace spinflex {

// One part of a partitioned mesh, in global numbering: what rank 0 sends to a rank and
// what a partition file stores per part.
struct PartData {
    int part = 0, parts = 1;
    GlobalIndex global_cell_count = 0, global_node_count = 0, global_boundary_face_count = 0;
    std::int32_t owned_cell_count = 0;
    std::vector<std::int64_t> cell_global_ids; // owned (ascending), then ghosts (ascending)
    std::vector<std::int32_t> cell_owners;
    std::vector<std::uint8_t> cell_types;
    std::vector<std::int32_t> cell_node_offsets;
    std::vector<std::int64_t> cell_nodes;      // global node ids
    std::vector<std::int64_t> node_global_ids; // ascending
    std::vector<std::int32_t> node_owners;
    std::vector<double> node_coordinates; // x, y, z per node
    std::vector<std::int64_t> boundary_face_global_ids;
    std::vector<std::int32_t> boundary_face_node_offsets;
    std::vector<std::int64_t> boundary_face_nodes; // global node ids
    std::vector<std::int32_t> boundary_face_markers;
    std::vector<std::string> marker_names;
};

// Splits a serial mesh into parts (on one process).
std::vector<PartData> split_mesh(const Mesh& mesh, const std::vector<int>& cell_part, int parts);

struct DistributedMesh {
    Mesh mesh;
    HaloExchange cell_halo, node_halo;
    GlobalIndex global_cell_count = 0, global_node_count = 0, global_boundary_face_count = 0;
    int rank = 0, ranks = 1;
};

// Builds the rank's mesh from its part, owned cells renumbered in reverse Cuthill-McKee
// order (locality of the face loops and sweeps) and nodes in order of first use.
DistributedMesh make_distributed_mesh(const Communicator& communicator, const PartData& part,
                                      const std::string& source_name);
// The same in the part's own order (no renumbering).
DistributedMesh build_local_mesh(const Communicator& communicator, const PartData& part,
                                 const std::string& source_name);

// Where the set-up's wall time goes, s (rank 0's clock; build: the slowest rank's).
struct DistributionTimes {
    double read = 0.0;      // rank 0 reads the file and builds the whole mesh's faces
    double partition = 0.0; // METIS
    double split = 0.0;     // rank 0 cuts the parts (owned cells, ghosts, nodes)
    double send = 0.0;      // the parts to their ranks
    double build = 0.0;     // each rank's faces, geometry, locality order and halos
};

// Rank 0 reads the mesh and partitions it with METIS; every rank receives its part.
// Collective; an input error on rank 0 is raised on every rank as CollectiveError.
DistributedMesh distribute_mesh(const Communicator& communicator, const std::string& mesh_path,
                                PartitionReport* report = nullptr,
                                DistributionTimes* times = nullptr);

} // namespace spinflex
