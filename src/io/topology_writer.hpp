// Mixed-element topologies of a distributed mesh in one HDF5 dataset, for XDMF: each
// record ([XDMF code, global node ids...]) at its place in global numbering, whatever
// rank holds it. Shared by the solution writer and the surface series.
#pragma once

#include "io/hdf5_file.hpp"
#include "parallel/communicator.hpp"
#include "partition/distributed_mesh.hpp"

#include <span>
#include <vector>

namespace spinflex {

// Global offsets of variable-length records (cells or boundary faces) from the lengths
// of the records this rank owns: a sum over ranks of one integer per global record.
inline std::vector<double> global_offsets(const Communicator& communicator, long long global_count,
                                          std::span<const std::int64_t> ids,
                                          std::span<const int> lengths) {
    std::vector<double> offsets(std::size_t(global_count) + 1, 0.0);
    for (std::size_t i = 0; i < ids.size(); ++i)
        offsets[std::size_t(ids[i]) + 1] = lengths[i];
    communicator.sum_in_place(std::span<double>(offsets).subspan(1));
    for (std::size_t i = 1; i < offsets.size(); ++i)
        offsets[i] += offsets[i - 1];
    return offsets;
}

// Variable-length records ([XDMF code, global node ids...] each) in one flat array: record
// i is values[offsets[i] .. offsets[i + 1]). (One vector per record cost an allocation per
// cell: 1.1 M of them for the fine missile's solution file.)
struct TopologyRecords {
    std::vector<std::int64_t> offsets{0}, values;
    void reserve(std::size_t records, std::size_t entries) {
        offsets.reserve(records + 1), values.reserve(entries);
    }
    void begin(std::int64_t code) { values.push_back(code); }
    void add(std::int64_t node) { values.push_back(node); }
    void end() { offsets.push_back(std::int64_t(values.size())); }
    std::size_t size() const { return offsets.size() - 1; }
    int length(std::size_t i) const { return int(offsets[i + 1] - offsets[i]); }
};

// Writes one mixed topology: [code, global node ids...] per record at its global place
// (each record a run of consecutive rows: no row number per value).
inline long long write_topology(const Communicator& communicator, const Hdf5File& file,
                                const std::string& name, long long global_count,
                                std::span<const std::int64_t> ids, const TopologyRecords& records) {
    std::vector<int> lengths(records.size());
    for (std::size_t i = 0; i < records.size(); ++i)
        lengths[i] = records.length(i);
    const auto offsets = global_offsets(communicator, global_count, ids, lengths);
    std::vector<std::int64_t> starts(records.size());
    for (std::size_t i = 0; i < records.size(); ++i)
        starts[i] = std::int64_t(offsets[std::size_t(ids[i])]);
    const auto total = std::size_t(offsets.back());
    file.write_row_runs<std::int64_t>(name, total, starts, records.offsets, records.values);
    return static_cast<long long>(total);
}

// The global rows of the nodes this rank writes (those it owns) and their local indices.
inline void owned_node_rows(const Communicator& communicator, const Mesh& mesh,
                            std::vector<std::int64_t>& rows, std::vector<Index>& local) {
    const bool serial = mesh.cell_global_ids.empty();
    rows.clear(), local.clear();
    for (Index n = 0; n < mesh.node_count(); ++n) {
        if (!serial && mesh.node_owner_rank[n] != communicator.rank()) continue;
        rows.push_back(serial ? n : mesh.node_global_ids[n]);
        local.push_back(n);
    }
}

// A node field (components per local node) written by the nodes' owners.
inline void write_node_field(const Communicator& communicator, const DistributedMesh& distributed,
                             const Hdf5File& file, const std::string& name,
                             std::span<const double> values, int components) {
    std::vector<std::int64_t> rows;
    std::vector<Index> local;
    owned_node_rows(communicator, distributed.mesh, rows, local);
    std::vector<double> data;
    data.reserve(local.size() * std::size_t(components));
    for (Index n : local)
        for (int k = 0; k < components; ++k)
            data.push_back(values[std::size_t(n) * components + k]);
    file.write_rows<double>(name, std::size_t(distributed.global_node_count),
                            std::size_t(components), rows, data);
}

} // namespace spinflex
