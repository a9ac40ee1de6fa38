#include "partition/distributed_mesh.hpp"

#include "core/collective_error.hpp"
#include "mesh/readers/mesh_reader.hpp"

#include <algorithm>
#include <chrono>
#include <numeric>
#include <unordered_map>

namespace spinflex {
namespace {

void append_cell(PartData& data, const Mesh& mesh, Index cell, int owner) {
    data.cell_global_ids.push_back(cell);
    data.cell_owners.push_back(owner);
    data.cell_types.push_back(std::uint8_t(mesh.cell_types[cell]));
    for (Index node : mesh.nodes_of_cell(cell))
        data.cell_nodes.push_back(node);
    data.cell_node_offsets.push_back(std::int32_t(data.cell_nodes.size()));
}

} // namespace

std::vector<PartData> split_mesh(const Mesh& mesh, const std::vector<int>& cell_part, int parts) {
    std::vector<std::vector<Index>> owned(parts), ghosts(parts);
    for (Index c = 0; c < mesh.cell_count(); ++c)
        owned[cell_part[c]].push_back(c);
    // Ghosts: every cell of another part that shares a node with an owned cell (the
    // stencil of the least-squares gradients; it contains the face neighbours). Only the
    // nodes whose cells lie in more than one part can give any: each cell at such a node
    // is a ghost of every other part present there. (Looping over every cell's nodes'
    // cells instead touched 100 M entries on the fine missile.)
    std::vector<int> present;
    for (Index n = 0; n < mesh.node_count(); ++n) {
        const Index begin = mesh.node_cell_offsets[n], end = mesh.node_cell_offsets[n + 1];
        present.clear();
        for (Index k = begin; k < end; ++k)
            if (std::find(present.begin(), present.end(), cell_part[mesh.node_cells[k]]) ==
                present.end())
                present.push_back(cell_part[mesh.node_cells[k]]);
        if (present.size() < 2) continue;
        for (Index k = begin; k < end; ++k) {
            const Index cell = mesh.node_cells[k];
            for (int p : present)
                if (p != cell_part[cell]) ghosts[p].push_back(cell);
        }
    }
    // A node belongs to the part of the lowest-numbered cell that uses it.
    std::vector<int> node_owner(mesh.node_count());
    for (Index n = 0; n < mesh.node_count(); ++n)
        node_owner[n] = cell_part[mesh.node_cells[mesh.node_cell_offsets[n]]];

    std::vector<PartData> result(parts);
    for (int p = 0; p < parts; ++p) {
        PartData& data = result[p];
        data.part = p;
        data.parts = parts;
        data.global_cell_count = mesh.cell_count();
        data.global_node_count = mesh.node_count();
        data.global_boundary_face_count = mesh.boundary_face_count();
        data.marker_names = mesh.marker_names;
        data.cell_node_offsets.assign(1, 0);
        data.boundary_face_node_offsets.assign(1, 0);
        auto& ghost = ghosts[p];
        std::sort(ghost.begin(), ghost.end());
        ghost.erase(std::unique(ghost.begin(), ghost.end()), ghost.end());
        for (Index c : owned[p])
            append_cell(data, mesh, c, p);
        data.owned_cell_count = std::int32_t(owned[p].size());
        for (Index c : ghost)
            append_cell(data, mesh, c, cell_part[c]);
        std::vector<std::int64_t> nodes(data.cell_nodes);
        std::sort(nodes.begin(), nodes.end());
        nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
        data.node_global_ids = nodes;
        for (std::int64_t n : nodes) {
            data.node_owners.push_back(node_owner[n]);
            const Vec3& x = mesh.nodes[n];
            data.node_coordinates.insert(data.node_coordinates.end(), {x.x, x.y, x.z});
        }
        for (Index f = mesh.interior_face_count; f < mesh.face_count(); ++f) {
            if (cell_part[mesh.face_owner[f]] != p) continue;
            data.boundary_face_global_ids.push_back(f - mesh.interior_face_count);
            for (Index node : mesh.nodes_of_face(f))
                data.boundary_face_nodes.push_back(node);
            data.boundary_face_node_offsets.push_back(
                std::int32_t(data.boundary_face_nodes.size()));
            data.boundary_face_markers.push_back(mesh.face_marker[f]);
        }
    }
    return result;
}

namespace {

// Reverse Cuthill-McKee order of the owned cells over their face graph: neighbouring
// cells get close indices, so the face loops and the Gauss-Seidel sweeps stay in cache.
// Each connected piece starts at its most upstream cell (least x: the free stream at zero
// incidence flows along +x, core/constants.hpp), so the levels are cross-sections of the
// flow and the order follows it. The block ILU(0) and Gauss-Seidel preconditioners of a
// supersonic flow need that: its first-order Jacobian is then nearly triangular. Started
// at a cell of least degree instead (the usual peripheral-cell guess), the whole coarse
// missile on one rank gave sub-iterations that fell 2.4, 1.7, 1.3 orders in 20 Newton
// steps at the coupled start, against 4.1, 3.2, 4.4 in 5 from the upstream end.
std::vector<Index> locality_order(const Mesh& mesh) {
    const Index owned = mesh.owned_cell_count;
    std::vector<std::vector<Index>> neighbours(owned);
    for (Index f = 0; f < mesh.interior_face_count; ++f) {
        const Index a = mesh.face_owner[f], b = mesh.face_neighbour[f];
        if (a < owned && b < owned) neighbours[a].push_back(b), neighbours[b].push_back(a);
    }
    std::vector<Index> order;
    order.reserve(owned);
    std::vector<char> seen(owned, 0);
    std::vector<double> streamwise(owned, 0.0); // x of the mean of each cell's nodes
    for (Index c = 0; c < owned; ++c) {
        const auto nodes = mesh.nodes_of_cell(c);
        for (Index n : nodes)
            streamwise[c] += mesh.nodes[n].x;
        streamwise[c] /= double(nodes.size());
    }
    std::vector<Index> upstream_first(owned);
    std::iota(upstream_first.begin(), upstream_first.end(), 0);
    std::stable_sort(upstream_first.begin(), upstream_first.end(),
                     [&](Index a, Index b) { return streamwise[a] < streamwise[b]; });
    for (Index start : upstream_first) { // one breadth-first pass per connected piece
        if (seen[start]) continue;
        std::size_t head = order.size();
        order.push_back(start);
        seen[start] = 1;
        while (head < order.size()) {
            const Index c = order[head++];
            std::vector<Index> next;
            for (Index n : neighbours[c])
                if (!seen[n]) seen[n] = 1, next.push_back(n);
            std::stable_sort(next.begin(), next.end(), [&](Index a, Index b) {
                return neighbours[a].size() < neighbours[b].size();
            });
            order.insert(order.end(), next.begin(), next.end());
        }
    }
    std::reverse(order.begin(), order.end());
    return order;
}

// The part with its owned cells in the given order and its nodes in order of first use.
PartData reordered(const PartData& part, const std::vector<Index>& order) {
    PartData result = part;
    result.cell_global_ids.clear();
    result.cell_owners.clear();
    result.cell_types.clear();
    result.cell_node_offsets.assign(1, 0);
    result.cell_nodes.clear();
    auto append = [&](std::size_t c) {
        result.cell_global_ids.push_back(part.cell_global_ids[c]);
        result.cell_owners.push_back(part.cell_owners[c]);
        result.cell_types.push_back(part.cell_types[c]);
        for (std::int32_t k = part.cell_node_offsets[c]; k < part.cell_node_offsets[c + 1]; ++k)
            result.cell_nodes.push_back(part.cell_nodes[k]);
        result.cell_node_offsets.push_back(std::int32_t(result.cell_nodes.size()));
    };
    for (Index c : order)
        append(std::size_t(c));
    for (std::size_t c = std::size_t(part.owned_cell_count); c < part.cell_global_ids.size(); ++c)
        append(c);
    std::unordered_map<std::int64_t, std::size_t> position;
    for (std::size_t n = 0; n < part.node_global_ids.size(); ++n)
        position.emplace(part.node_global_ids[n], n);
    std::vector<char> placed(part.node_global_ids.size(), 0);
    result.node_global_ids.clear();
    result.node_owners.clear();
    result.node_coordinates.clear();
    for (std::int64_t id : result.cell_nodes) {
        const std::size_t n = position.at(id);
        if (placed[n]) continue;
        placed[n] = 1;
        result.node_global_ids.push_back(id);
        result.node_owners.push_back(part.node_owners[n]);
        result.node_coordinates.insert(result.node_coordinates.end(),
                                       part.node_coordinates.begin() + 3 * n,
                                       part.node_coordinates.begin() + 3 * n + 3);
    }
    return result;
}

// A part's node numbering: global id -> local index, and the error for a node it lacks.
class LocalNodes {
  public:
    LocalNodes(const PartData& part, const std::string& source) : part_(part), source_(source) {
        index_.reserve(part.node_global_ids.size());
        for (std::size_t n = 0; n < part.node_global_ids.size(); ++n)
            index_.emplace(part.node_global_ids[n], Index(n));
    }
    Index operator()(std::int64_t global) const {
        const auto it = index_.find(global);
        if (it == index_.end())
            throw Error(source_ + ": part " + std::to_string(part_.part) + " uses node " +
                        std::to_string(global) + " that it does not hold");
        return it->second;
    }

  private:
    const PartData& part_;
    const std::string& source_;
    std::unordered_map<std::int64_t, Index> index_;
};

// The part's nodes and cells in local numbering (the input of build_connectivity).
void fill_local_cells(Mesh& mesh, const PartData& part, const LocalNodes& to_local,
                      const std::string& source) {
    mesh.nodes.resize(part.node_global_ids.size());
    for (std::size_t n = 0; n < mesh.nodes.size(); ++n)
        mesh.nodes[n] = {part.node_coordinates[3 * n], part.node_coordinates[3 * n + 1],
                         part.node_coordinates[3 * n + 2]};
    mesh.node_global_ids = part.node_global_ids;
    mesh.node_owner_rank.assign(part.node_owners.begin(), part.node_owners.end());
    for (std::uint8_t type : part.cell_types) {
        if (type >= cell_type_count) throw Error(source + ": invalid cell type in part data");
        mesh.cell_types.push_back(CellType(type));
    }
    mesh.cell_node_offsets = part.cell_node_offsets;
    mesh.cell_nodes.resize(part.cell_nodes.size());
    for (std::size_t k = 0; k < part.cell_nodes.size(); ++k)
        mesh.cell_nodes[k] = to_local(part.cell_nodes[k]);
    mesh.cell_global_ids = part.cell_global_ids;
    mesh.cell_owner_rank.assign(part.cell_owners.begin(), part.cell_owners.end());
    mesh.owned_cell_count = part.owned_cell_count;
    mesh.marker_names = part.marker_names;
}

// The part's boundary-face nodes in local numbering.
std::vector<Index> local_boundary_nodes(const PartData& part, const LocalNodes& to_local) {
    std::vector<Index> face_nodes(part.boundary_face_nodes.size());
    for (std::size_t k = 0; k < face_nodes.size(); ++k)
        face_nodes[k] = to_local(part.boundary_face_nodes[k]);
    return face_nodes;
}

} // namespace

DistributedMesh make_distributed_mesh(const Communicator& communicator, const PartData& given,
                                      const std::string& source) {
    // First the faces in the part's order to find the locality order (no geometry, maps or
    // halos: they are built once, in that order).
    Mesh faces;
    const LocalNodes to_local(given, source);
    fill_local_cells(faces, given, to_local, source);
    build_connectivity(faces, given.boundary_face_node_offsets,
                       local_boundary_nodes(given, to_local), given.boundary_face_markers, source,
                       Connectivity::faces_only);
    return build_local_mesh(communicator, reordered(given, locality_order(faces)), source);
}

DistributedMesh build_local_mesh(const Communicator& communicator, const PartData& part,
                                 const std::string& source) {
    DistributedMesh result;
    result.rank = communicator.rank();
    result.ranks = communicator.size();
    result.global_cell_count = part.global_cell_count;
    result.global_node_count = part.global_node_count;
    result.global_boundary_face_count = part.global_boundary_face_count;
    Mesh& mesh = result.mesh;
    const LocalNodes to_local(part, source);
    fill_local_cells(mesh, part, to_local, source);
    build_connectivity(mesh, part.boundary_face_node_offsets, local_boundary_nodes(part, to_local),
                       part.boundary_face_markers, source);
    for (GlobalIndex& id : mesh.boundary_face_global_ids)
        id = part.boundary_face_global_ids[id];
    result.cell_halo = HaloExchange(communicator, mesh.cell_global_ids, mesh.cell_owner_rank);
    result.node_halo = HaloExchange(communicator, mesh.node_global_ids, mesh.node_owner_rank);
    return result;
}

namespace {

void send_part(const Communicator& c, const PartData& d, int to) {
    c.send(std::vector<std::int64_t>{d.part, d.parts, d.global_cell_count, d.global_node_count,
                                     d.global_boundary_face_count, d.owned_cell_count},
           to, 1);
    c.send(d.cell_global_ids, to, 2);
    c.send(d.cell_owners, to, 3);
    c.send(d.cell_types, to, 4);
    c.send(d.cell_node_offsets, to, 5);
    c.send(d.cell_nodes, to, 6);
    c.send(d.node_global_ids, to, 7);
    c.send(d.node_owners, to, 8);
    c.send(d.node_coordinates, to, 9);
    c.send(d.boundary_face_global_ids, to, 10);
    c.send(d.boundary_face_node_offsets, to, 11);
    c.send(d.boundary_face_nodes, to, 12);
    c.send(d.boundary_face_markers, to, 13);
    std::vector<char> names;
    for (const std::string& name : d.marker_names)
        names.insert(names.end(), name.c_str(), name.c_str() + name.size() + 1);
    c.send(names, to, 14);
}

PartData receive_part(const Communicator& c) {
    PartData d;
    const auto header = c.receive<std::int64_t>(0, 1);
    d.part = int(header[0]);
    d.parts = int(header[1]);
    d.global_cell_count = header[2];
    d.global_node_count = header[3];
    d.global_boundary_face_count = header[4];
    d.owned_cell_count = std::int32_t(header[5]);
    d.cell_global_ids = c.receive<std::int64_t>(0, 2);
    d.cell_owners = c.receive<std::int32_t>(0, 3);
    d.cell_types = c.receive<std::uint8_t>(0, 4);
    d.cell_node_offsets = c.receive<std::int32_t>(0, 5);
    d.cell_nodes = c.receive<std::int64_t>(0, 6);
    d.node_global_ids = c.receive<std::int64_t>(0, 7);
    d.node_owners = c.receive<std::int32_t>(0, 8);
    d.node_coordinates = c.receive<double>(0, 9);
    d.boundary_face_global_ids = c.receive<std::int64_t>(0, 10);
    d.boundary_face_node_offsets = c.receive<std::int32_t>(0, 11);
    d.boundary_face_nodes = c.receive<std::int64_t>(0, 12);
    d.boundary_face_markers = c.receive<std::int32_t>(0, 13);
    const auto names = c.receive<char>(0, 14);
    for (std::size_t begin = 0; begin < names.size();) {
        const std::size_t end = std::find(names.begin() + begin, names.end(), '\0') - names.begin();
        d.marker_names.emplace_back(names.begin() + begin, names.begin() + end);
        begin = end + 1;
    }
    return d;
}

} // namespace

DistributedMesh distribute_mesh(const Communicator& communicator, const std::string& path,
                                PartitionReport* report, DistributionTimes* times) {
    using Clock = std::chrono::steady_clock;
    auto seconds_since = [](Clock::time_point start) {
        return std::chrono::duration<double>(Clock::now() - start).count();
    };
    DistributionTimes spent;
    std::string failure;
    std::vector<PartData> parts;
    PartitionReport local_report;
    if (communicator.is_root()) {
        try {
            auto start = Clock::now();
            const Mesh mesh = read_mesh(path);
            spent.read = seconds_since(start);
            start = Clock::now();
            const std::vector<int> cell_part =
                partition_cells(mesh, communicator.size(), &local_report);
            spent.partition = seconds_since(start);
            start = Clock::now();
            parts = split_mesh(mesh, cell_part, communicator.size());
            spent.split = seconds_since(start);
        } catch (const std::exception& error) {
            failure = error.what();
        }
    }
    communicator.broadcast(failure);
    if (!failure.empty()) throw CollectiveError(failure);
    PartData mine;
    auto start = Clock::now();
    if (communicator.is_root()) {
        for (int r = 1; r < communicator.size(); ++r)
            send_part(communicator, parts[r], r);
        mine = std::move(parts[0]);
        parts.clear();
    } else {
        mine = receive_part(communicator);
    }
    spent.send = seconds_since(start);
    if (report) *report = local_report;
    start = Clock::now();
    DistributedMesh result = make_distributed_mesh(communicator, mine, path);
    spent.build = communicator.max(seconds_since(start));
    if (times) *times = spent;
    return result;
}

} // namespace spinflex
