#include "partition/partition_file.hpp"

#include "core/collective_error.hpp"
#include "io/hdf5_file.hpp"
#include "partition/file_digest.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>

namespace spinflex {
namespace {

std::string group_name(int part) {
    char name[32];
    std::snprintf(name, sizeof name, "/part_%06d", part);
    return name;
}

} // namespace

void write_partition_file(const std::string& path, const std::vector<PartData>& parts,
                          const PartitionReport& report, const std::string& source) {
    Hdf5File file(path, Hdf5Mode::create);
    file.write_attribute("/", "format", std::string("spinflex partitioned mesh 1"));
    file.write_attribute("/", "source_mesh", source);
    // (source may be only a name, e.g. in tests: then no digest is recorded or checked)
    if (std::filesystem::is_regular_file(source))
        file.write_attribute("/", "source_mesh_digest", file_digest(source));
    file.write_attribute("/", "parts", (long long)parts.size());
    file.write_attribute("/", "edge_cut", report.edge_cut);
    file.write_attribute("/", "load_imbalance", report.load_imbalance);
    for (const PartData& d : parts) {
        const std::string g = group_name(d.part);
        file.create_group(g);
        file.write_attribute(g, "global_cell_count", (long long)d.global_cell_count);
        file.write_attribute(g, "global_node_count", (long long)d.global_node_count);
        file.write_attribute(g, "global_boundary_face_count",
                             (long long)d.global_boundary_face_count);
        file.write_attribute(g, "owned_cell_count", (long long)d.owned_cell_count);
        file.write<std::int64_t>(g + "/cell_global_ids", d.cell_global_ids);
        file.write<std::int32_t>(g + "/cell_owners", d.cell_owners);
        file.write<std::uint8_t>(g + "/cell_types", d.cell_types);
        file.write<std::int32_t>(g + "/cell_node_offsets", d.cell_node_offsets);
        file.write<std::int64_t>(g + "/cell_nodes", d.cell_nodes);
        file.write<std::int64_t>(g + "/node_global_ids", d.node_global_ids);
        file.write<std::int32_t>(g + "/node_owners", d.node_owners);
        file.write<double>(g + "/node_coordinates", d.node_coordinates, 3);
        file.write<std::int64_t>(g + "/boundary_face_global_ids", d.boundary_face_global_ids);
        file.write<std::int32_t>(g + "/boundary_face_node_offsets", d.boundary_face_node_offsets);
        file.write<std::int64_t>(g + "/boundary_face_nodes", d.boundary_face_nodes);
        file.write<std::int32_t>(g + "/boundary_face_markers", d.boundary_face_markers);
        file.write_strings(g + "/marker_names", d.marker_names);
    }
}

std::string partition_file_source_digest(const std::string& path) {
    Hdf5File file(path, Hdf5Mode::read);
    if (!file.has_attribute("/", "source_mesh_digest")) return "";
    return file.read_string_attribute("/", "source_mesh_digest");
}

int partition_file_part_count(const std::string& path) {
    Hdf5File file(path, Hdf5Mode::read);
    if (file.read_string_attribute("/", "format") != "spinflex partitioned mesh 1")
        throw Error(path + ": not a spinflex partitioned mesh file");
    return int(file.read_integer_attribute("/", "parts"));
}

PartData read_partition(const std::string& path, int part) {
    Hdf5File file(path, Hdf5Mode::read);
    const std::string g = group_name(part);
    if (!file.exists(g)) throw Error(path + ": no part " + std::to_string(part));
    PartData d;
    d.part = part;
    d.parts = int(file.read_integer_attribute("/", "parts"));
    d.global_cell_count = file.read_integer_attribute(g, "global_cell_count");
    d.global_node_count = file.read_integer_attribute(g, "global_node_count");
    d.global_boundary_face_count = file.read_integer_attribute(g, "global_boundary_face_count");
    d.owned_cell_count = std::int32_t(file.read_integer_attribute(g, "owned_cell_count"));
    d.cell_global_ids = file.read<std::int64_t>(g + "/cell_global_ids");
    d.cell_owners = file.read<std::int32_t>(g + "/cell_owners");
    d.cell_types = file.read<std::uint8_t>(g + "/cell_types");
    d.cell_node_offsets = file.read<std::int32_t>(g + "/cell_node_offsets");
    d.cell_nodes = file.read<std::int64_t>(g + "/cell_nodes");
    d.node_global_ids = file.read<std::int64_t>(g + "/node_global_ids");
    d.node_owners = file.read<std::int32_t>(g + "/node_owners");
    d.node_coordinates = file.read<double>(g + "/node_coordinates");
    d.boundary_face_global_ids = file.read<std::int64_t>(g + "/boundary_face_global_ids");
    d.boundary_face_node_offsets = file.read<std::int32_t>(g + "/boundary_face_node_offsets");
    d.boundary_face_nodes = file.read<std::int64_t>(g + "/boundary_face_nodes");
    d.boundary_face_markers = file.read<std::int32_t>(g + "/boundary_face_markers");
    d.marker_names = file.read_strings(g + "/marker_names");
    const std::size_t cells = d.cell_global_ids.size();
    if (d.cell_owners.size() != cells || d.cell_types.size() != cells ||
        d.cell_node_offsets.size() != cells + 1 ||
        d.node_coordinates.size() != 3 * d.node_global_ids.size() ||
        d.cell_node_offsets.back() != std::int32_t(d.cell_nodes.size()))
        throw Error(path + ": part " + std::to_string(part) + " has inconsistent array sizes");
    return d;
}

DistributedMesh read_partition_file(const Communicator& communicator, const std::string& path,
                                    DistributionTimes* times) {
    using Clock = std::chrono::steady_clock;
    auto seconds_since = [](Clock::time_point start) {
        return std::chrono::duration<double>(Clock::now() - start).count();
    };
    std::string failure;
    PartData part;
    auto start = Clock::now();
    try {
        const int parts = partition_file_part_count(path);
        if (parts != communicator.size())
            throw Error(path + ": the file has " + std::to_string(parts) +
                        " parts but the job runs on " + std::to_string(communicator.size()) +
                        " ranks (re-run `spinflex partition --parts " +
                        std::to_string(communicator.size()) + "`)");
        part = read_partition(path, communicator.rank());
    } catch (const std::exception& error) {
        failure = error.what();
    }
    // Every rank learns whether any failed, so none waits in the halo set-up.
    if (communicator.any(!failure.empty())) {
        std::vector<char> message(failure.begin(), failure.end());
        const auto all = communicator.all_gather(message);
        throw CollectiveError(all.empty() ? "reading the partition file failed"
                                          : std::string(all.begin(), all.end()));
    }
    DistributionTimes spent;
    spent.read = communicator.max(seconds_since(start));
    start = Clock::now();
    DistributedMesh result = make_distributed_mesh(communicator, part, path);
    spent.build = communicator.max(seconds_since(start));
    if (times) *times = spent;
    return result;
}

} // namespace spinflex
