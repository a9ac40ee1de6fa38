#include "partition/mesh_fingerprint.hpp"

#include "core/fnv_hash.hpp"

#include <cstdio>

namespace spinflex {
namespace {

// Adds a record's hash to the four 16-bit lane sums (exact in 64 bits for 2^47 records).
void accumulate(std::vector<long long>& lanes, std::uint64_t hash) {
    for (int lane = 0; lane < 4; ++lane)
        lanes[lane] += (long long)((hash >> (16 * lane)) & 0xffff);
}

} // namespace

std::string mesh_fingerprint(const Communicator& communicator, const DistributedMesh& distributed) {
    const Mesh& mesh = distributed.mesh;
    const bool serial = mesh.cell_global_ids.empty();
    auto node_id = [&](Index n) { return serial ? GlobalIndex(n) : mesh.node_global_ids[n]; };
    std::vector<long long> lanes(8, 0);
    std::vector<long long> cells(4, 0), faces(4, 0);
    for (Index c = 0; c < mesh.owned_cell_count; ++c) {
        Fnv cell;
        cell.add(std::uint64_t(serial ? c : mesh.cell_global_ids[c]));
        cell.add(std::uint64_t(mesh.cell_types[c]));
        for (Index n : mesh.nodes_of_cell(c)) {
            cell.add(std::uint64_t(node_id(n)));
            cell.add(mesh.nodes[n]);
        }
        accumulate(cells, cell.h);
    }
    for (Index b = 0; b < mesh.boundary_face_count(); ++b) {
        const Index f = mesh.interior_face_count + b;
        Fnv face;
        face.add(std::uint64_t(mesh.boundary_face_global_ids[b]));
        face.add(std::uint64_t(mesh.face_marker[f]));
        // The face's nodes as a set: sum and xor of their ids (the order is the rank's).
        std::uint64_t sum = 0, mixed = 0;
        for (Index n : mesh.nodes_of_face(f)) {
            sum += std::uint64_t(node_id(n));
            mixed ^= std::uint64_t(node_id(n)) * 0x9e3779b97f4a7c15ull;
        }
        face.add(sum), face.add(mixed);
        accumulate(faces, face.h);
    }
    for (int lane = 0; lane < 4; ++lane) {
        lanes[lane] = communicator.sum(cells[lane]);
        lanes[4 + lane] = communicator.sum(faces[lane]);
    }
    Fnv total;
    for (long long lane : lanes)
        total.add(std::uint64_t(lane));
    total.add(std::uint64_t(distributed.global_cell_count));
    total.add(std::uint64_t(distributed.global_node_count));
    total.add(std::uint64_t(distributed.global_boundary_face_count));
    for (const std::string& name : mesh.marker_names)
        for (char ch : name)
            total.add(std::uint64_t((unsigned char)ch));
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", (unsigned long long)total.h);
    return text;
}

} // namespace spinflex
