// Pre-partitioned mesh files (HDF5), written by `spinflex partition` and read by each
// rank of a large run, so that no rank ever holds the whole mesh. Layout: attributes
// parts, global counts; group /part_NNNNNN per part with the PartData arrays.
#pragma once

#include "partition/distributed_mesh.hpp"

#include <string>
#include <vector>

namespace spinflex {

void write_partition_file(const std::string& path, const std::vector<PartData>& parts,
                          const PartitionReport& report, const std::string& mesh_source);
PartData read_partition(const std::string& path, int part);
int partition_file_part_count(const std::string& path);
// The file_digest of the mesh file the partition file was made from ("" when not recorded).
std::string partition_file_source_digest(const std::string& path);

// Collective: rank r reads part r; the file must have as many parts as ranks.
// times (when given): read (this rank's part, the slowest rank) and build (the local meshes).
DistributedMesh read_partition_file(const Communicator& communicator, const std::string& path,
                                    DistributionTimes* times = nullptr);

} // namespace spinflex
