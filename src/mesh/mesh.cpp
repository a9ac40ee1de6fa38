#include "mesh/mesh.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <array>
#include <numeric>

namespace spinflex {

void MeshInput::add_cell(CellType type, std::initializer_list<Index> cell) {
    cell_types.push_back(type);
    cell_nodes.insert(cell_nodes.end(), cell.begin(), cell.end());
    cell_node_offsets.push_back(Index(cell_nodes.size()));
}

void MeshInput::add_boundary_face(Index marker, std::initializer_list<Index> face) {
    boundary_face_markers.push_back(marker);
    boundary_face_nodes.insert(boundary_face_nodes.end(), face.begin(), face.end());
    boundary_face_node_offsets.push_back(Index(boundary_face_nodes.size()));
}

namespace {
template <class T> std::size_t bytes(const std::vector<T>& v) {
    return v.capacity() * sizeof(T);
}
} // namespace

std::size_t Mesh::memory_bytes() const {
    std::size_t total = bytes(nodes) + bytes(cell_types) + bytes(cell_node_offsets) +
                        bytes(cell_nodes) + bytes(cell_global_ids) + bytes(node_global_ids) +
                        bytes(cell_owner_rank) + bytes(node_owner_rank) + bytes(face_node_offsets) +
                        bytes(face_nodes) + bytes(face_owner) + bytes(face_neighbour) +
                        bytes(face_marker) + bytes(face_area_vector) + bytes(face_centroid) +
                        bytes(boundary_face_global_ids) + bytes(cell_volume) +
                        bytes(cell_centroid) + bytes(cell_face_offsets) + bytes(cell_faces) +
                        bytes(node_cell_offsets) + bytes(node_cells);
    for (const std::string& name : marker_names)
        total += name.capacity();
    return total;
}

Index Mesh::marker_index(const std::string& marker) const {
    auto it = std::find(marker_names.begin(), marker_names.end(), marker);
    return it == marker_names.end() ? -1 : Index(it - marker_names.begin());
}

namespace {

using FaceKey = std::array<Index, 4>; // sorted node indices, -1 padding for triangles

// Triangles get -1 in front, so a triangle and a quadrilateral never compare equal.
FaceKey make_key(const Index* nodes, int count) {
    FaceKey key{-1, nodes[0], nodes[1], nodes[2]};
    if (count == 4) key[0] = nodes[3];
    std::sort(key.begin(), key.end());
    return key;
}

struct CellFaceEntry {
    FaceKey key;
    Index cell;
    std::uint8_t local_face;
};

std::string describe_nodes(const Mesh& mesh, const FaceKey& key) {
    std::string text;
    for (Index node : key) {
        if (node < 0) continue;
        const GlobalIndex id = mesh.node_global_ids.empty() ? node : mesh.node_global_ids[node];
        if (!text.empty()) text += ' ';
        text += std::to_string(id + 1);
    }
    return text;
}

GlobalIndex global_cell_id(const Mesh& mesh, Index cell) {
    return mesh.cell_global_ids.empty() ? cell : mesh.cell_global_ids[cell];
}

struct FaceRecord {
    Index owner, neighbour, marker;
    std::uint8_t local_face;
    Index input_index = -1; // boundary faces: position in the given boundary list
};

void append_faces(Mesh& mesh, std::vector<FaceRecord>& records) {
    for (const FaceRecord& record : records) {
        const CellType type = mesh.cell_types[record.owner];
        const LocalFace& local = local_faces(type)[record.local_face];
        const auto cell = mesh.nodes_of_cell(record.owner);
        for (int i = 0; i < local.node_count; ++i)
            mesh.face_nodes.push_back(cell[local.nodes[i]]);
        mesh.face_node_offsets.push_back(Index(mesh.face_nodes.size()));
        mesh.face_owner.push_back(record.owner);
        mesh.face_neighbour.push_back(record.neighbour);
        mesh.face_marker.push_back(record.marker);
    }
}

void build_cell_faces(Mesh& mesh) {
    const Index cells = mesh.cell_count();
    std::vector<Index> count(cells + 1, 0);
    for (Index f = 0; f < mesh.face_count(); ++f) {
        ++count[mesh.face_owner[f] + 1];
        if (mesh.face_neighbour[f] >= 0) ++count[mesh.face_neighbour[f] + 1];
    }
    std::partial_sum(count.begin(), count.end(), count.begin());
    mesh.cell_face_offsets = count;
    mesh.cell_faces.assign(count.back(), 0);
    for (Index f = 0; f < mesh.face_count(); ++f) {
        mesh.cell_faces[count[mesh.face_owner[f]]++] = f;
        if (mesh.face_neighbour[f] >= 0) mesh.cell_faces[count[mesh.face_neighbour[f]]++] = f;
    }
}

void build_node_cells(Mesh& mesh) {
    std::vector<Index> count(mesh.node_count() + 1, 0);
    for (Index node : mesh.cell_nodes)
        ++count[node + 1];
    std::partial_sum(count.begin(), count.end(), count.begin());
    mesh.node_cell_offsets = count;
    mesh.node_cells.assign(count.back(), 0);
    for (Index c = 0; c < mesh.cell_count(); ++c)
        for (Index node : mesh.nodes_of_cell(c))
            mesh.node_cells[count[node]++] = c;
}

} // namespace

void build_connectivity(Mesh& mesh, const std::vector<Index>& boundary_offsets,
                        const std::vector<Index>& boundary_nodes,
                        const std::vector<Index>& boundary_markers, const std::string& source,
                        Connectivity level) {
    const Index cells = mesh.cell_count();
    if (mesh.cell_global_ids.empty()) {
        mesh.owned_cell_count = cells;
    }
    std::vector<CellFaceEntry> entries;
    entries.reserve(std::size_t(cells) * 4 + 16);
    for (Index c = 0; c < cells; ++c) {
        const auto cell = mesh.nodes_of_cell(c);
        const auto faces = local_faces(mesh.cell_types[c]);
        for (std::size_t lf = 0; lf < faces.size(); ++lf) {
            Index nodes[4];
            for (int i = 0; i < faces[lf].node_count; ++i)
                nodes[i] = cell[faces[lf].nodes[i]];
            entries.push_back({make_key(nodes, faces[lf].node_count), c, std::uint8_t(lf)});
        }
    }
    std::sort(entries.begin(), entries.end(), [](const CellFaceEntry& a, const CellFaceEntry& b) {
        return a.key < b.key || (a.key == b.key && a.cell < b.cell);
    });

    const Index boundary_count = Index(boundary_markers.size());
    std::vector<std::pair<FaceKey, Index>> boundary_keys(boundary_count);
    for (Index b = 0; b < boundary_count; ++b) {
        const Index begin = boundary_offsets[b];
        boundary_keys[b] = {make_key(&boundary_nodes[begin], boundary_offsets[b + 1] - begin), b};
    }
    std::sort(boundary_keys.begin(), boundary_keys.end());
    for (Index b = 1; b < boundary_count; ++b)
        if (boundary_keys[b].first == boundary_keys[b - 1].first)
            throw input_error(source, 0,
                              "boundary face with nodes " +
                                  describe_nodes(mesh, boundary_keys[b].first) + " is given twice");
    std::vector<char> boundary_used(boundary_count, 0);

    std::vector<FaceRecord> interior, boundary;
    interior.reserve(entries.size() / 2 + 1);
    for (std::size_t i = 0; i < entries.size();) {
        std::size_t j = i + 1;
        while (j < entries.size() && entries[j].key == entries[i].key)
            ++j;
        const CellFaceEntry& first = entries[i];
        const bool first_owned = first.cell < mesh.owned_cell_count;
        if (j - i == 2) {
            if (first_owned)
                interior.push_back({first.cell, entries[i + 1].cell, -1, first.local_face});
        } else if (j - i == 1) {
            auto it = std::lower_bound(boundary_keys.begin(), boundary_keys.end(),
                                       std::make_pair(first.key, Index(-1)));
            const bool on_marker = it != boundary_keys.end() && it->first == first.key;
            if (on_marker) {
                boundary_used[it->second] = 1;
                if (first_owned)
                    boundary.push_back({first.cell, -1, boundary_markers[it->second],
                                        first.local_face, it->second});
            } else if (first_owned) {
                throw input_error(
                    source, 0,
                    "face with nodes " + describe_nodes(mesh, first.key) + " of cell " +
                        std::to_string(global_cell_id(mesh, first.cell) + 1) +
                        " is neither shared with another cell nor on a boundary marker "
                        "(missing marker section or a hole in the mesh)");
            }
        } else {
            throw input_error(source, 0,
                              "face with nodes " + describe_nodes(mesh, first.key) +
                                  " is shared by " + std::to_string(j - i) +
                                  " cells (expected at most 2)");
        }
        i = j;
    }
    const bool serial = mesh.owned_cell_count == cells;
    for (Index b = 0; b < boundary_count && serial; ++b)
        if (!boundary_used[b]) {
            FaceKey key = make_key(&boundary_nodes[boundary_offsets[b]],
                                   boundary_offsets[b + 1] - boundary_offsets[b]);
            throw input_error(source, 0,
                              "boundary face with nodes " + describe_nodes(mesh, key) +
                                  " on marker '" + mesh.marker_names[boundary_markers[b]] +
                                  "' is not a face of any cell");
        }

    // Faces in the order the loops want: interior by owner cell, boundary by marker.
    std::stable_sort(interior.begin(), interior.end(),
                     [](const FaceRecord& a, const FaceRecord& b) { return a.owner < b.owner; });
    std::stable_sort(boundary.begin(), boundary.end(),
                     [](const FaceRecord& a, const FaceRecord& b) {
                         return a.marker < b.marker || (a.marker == b.marker && a.owner < b.owner);
                     });
    mesh.face_node_offsets.assign(1, 0);
    mesh.face_nodes.clear();
    mesh.face_owner.clear();
    mesh.face_neighbour.clear();
    mesh.face_marker.clear();
    append_faces(mesh, interior);
    mesh.interior_face_count = Index(interior.size());
    append_faces(mesh, boundary);
    // A mesh as read numbers its boundary faces in this order; a rank's part (global ids
    // given, even on one rank where every cell is owned) keeps the position in the list it
    // was given, which the caller maps to the global id.
    const bool as_read = mesh.cell_global_ids.empty();
    mesh.boundary_face_global_ids.resize(boundary.size());
    for (std::size_t b = 0; b < boundary.size(); ++b)
        mesh.boundary_face_global_ids[b] = as_read ? GlobalIndex(b) : boundary[b].input_index;
    if (level == Connectivity::faces_only) return;

    build_cell_faces(mesh);
    build_node_cells(mesh);
    compute_geometry(mesh);
}

namespace {

// Area vector, area-weighted centroid and area of a polygon face given by its nodes; a
// quadrilateral is four triangles about the mean of its nodes. The split depends on the
// face's nodes only, so both cells of a face (and the swept volumes of the ALE solver)
// see the same surface even when it is not planar.
template <class Triangle> void for_each_triangle(const Vec3* x, int count, Triangle&& triangle) {
    if (count == 3) {
        triangle(x[0], x[1], x[2]);
        return;
    }
    const Vec3 centre = (x[0] + x[1] + x[2] + x[3]) * 0.25;
    for (int i = 0; i < 4; ++i)
        triangle(centre, x[i], x[(i + 1) % 4]);
}

} // namespace

void compute_geometry(Mesh& mesh) {
    const Index cells = mesh.cell_count();
    const Index faces = mesh.face_count();
    mesh.face_area_vector.assign(faces, Vec3{});
    mesh.face_centroid.assign(faces, Vec3{});
    for (Index f = 0; f < faces; ++f) {
        const auto face = mesh.nodes_of_face(f);
        Vec3 x[4];
        for (std::size_t i = 0; i < face.size(); ++i)
            x[i] = mesh.nodes[face[i]];
        Vec3 area, weighted;
        double total = 0.0;
        for_each_triangle(x, int(face.size()), [&](const Vec3& a, const Vec3& b, const Vec3& c) {
            const Vec3 s = 0.5 * cross(b - a, c - a);
            area += s;
            const double magnitude = norm(s);
            weighted += (a + b + c) * (magnitude / 3.0);
            total += magnitude;
        });
        mesh.face_area_vector[f] = area;
        mesh.face_centroid[f] = total > 0.0 ? weighted * (1.0 / total) : x[0];
    }
    // Cells from their own faces (a ghost cell's faces are not all in the face list):
    // tetrahedra from the node average to every face triangle, so round-off stays
    // relative to the cell size.
    mesh.cell_volume.assign(cells, 0.0);
    mesh.cell_centroid.assign(cells, Vec3{});
    for (Index c = 0; c < cells; ++c) {
        const auto nodes = mesh.nodes_of_cell(c);
        Vec3 reference;
        for (Index node : nodes)
            reference += mesh.nodes[node];
        reference *= 1.0 / double(nodes.size());
        double volume = 0.0;
        Vec3 moment;
        for (const LocalFace& local : local_faces(mesh.cell_types[c])) {
            Vec3 x[4];
            for (int i = 0; i < local.node_count; ++i)
                x[i] = mesh.nodes[nodes[local.nodes[i]]];
            for_each_triangle(
                x, local.node_count, [&](const Vec3& a, const Vec3& b, const Vec3& d) {
                    const double v =
                        dot(cross(b - a, d - a), (a + b + d) * (1.0 / 3.0) - reference) / 6.0;
                    volume += v;
                    moment += (reference + a + b + d) * (0.25 * v);
                });
        }
        mesh.cell_volume[c] = volume;
        mesh.cell_centroid[c] = volume != 0.0 ? moment * (1.0 / volume) : reference;
    }
}

Mesh build_mesh(MeshInput input, const std::string& source) {
    Mesh mesh;
    mesh.nodes = std::move(input.nodes);
    mesh.cell_types = std::move(input.cell_types);
    mesh.cell_node_offsets = std::move(input.cell_node_offsets);
    mesh.cell_nodes = std::move(input.cell_nodes);
    mesh.marker_names = std::move(input.marker_names);
    mesh.owned_cell_count = mesh.cell_count();
    build_connectivity(mesh, input.boundary_face_node_offsets, input.boundary_face_nodes,
                       input.boundary_face_markers, source);
    for (Index c = 0; c < mesh.cell_count(); ++c) {
        if (mesh.cell_volume[c] > 0.0) continue;
        const long long where =
            c < Index(input.cell_source_location.size()) ? input.cell_source_location[c] : 0;
        const std::string what = "cell " + std::to_string(c + 1) + " (" +
                                 std::string(name(mesh.cell_types[c])) + ") has volume " +
                                 std::to_string(mesh.cell_volume[c]) +
                                 " m^3: inverted or degenerate element (check its node order)";
        if (input.source_is_binary) throw binary_input_error(source, where, what);
        throw input_error(source, where, what);
    }
    return mesh;
}

} // namespace spinflex
