// The unstructured hybrid mesh that every module uses: nodes, cells (tet, pyramid,
// prism, hex) in compressed-row form, boundary faces grouped by named markers, and the
// face-based connectivity and geometry built once from them (build_connectivity).
//
// Plain arrays (structure of arrays) so that the flow solver's loops run over
// contiguous data. Indices are local (int32); global ids (int64) are kept for the
// distributed case, where a rank's mesh holds its owned cells first, then ghosts.
#pragma once

#include "core/vec3.hpp"
#include "mesh/cell_type.hpp"

#include <cstdint>
#include <initializer_list>
#include <span>
#include <string>
#include <vector>

namespace spinflex {

using Index = std::int32_t;
using GlobalIndex = std::int64_t;

// What a reader produces: the mesh as the file describes it.
struct MeshInput {
    std::vector<Vec3> nodes;
    std::vector<CellType> cell_types;
    std::vector<Index> cell_node_offsets{0}; // size cells + 1
    std::vector<Index> cell_nodes;
    std::vector<Index> boundary_face_node_offsets{0};
    std::vector<Index> boundary_face_nodes; // outward orientation is not assumed
    std::vector<Index> boundary_face_markers;
    std::vector<std::string> marker_names;
    // Where each cell was read (line of a text file, byte offset of a binary one), so
    // that an inverted element can be reported at its place in the file.
    std::vector<long long> cell_source_location;
    bool source_is_binary = false;

    Index cell_count() const { return Index(cell_types.size()); }
    Index node_count() const { return Index(nodes.size()); }
    Index boundary_face_count() const { return Index(boundary_face_markers.size()); }
    void add_cell(CellType type, std::initializer_list<Index> nodes);
    void add_boundary_face(Index marker, std::initializer_list<Index> nodes);
};

struct Mesh {
    // --- as read (or as distributed) ---
    std::vector<Vec3> nodes;
    std::vector<CellType> cell_types;
    std::vector<Index> cell_node_offsets{0};
    std::vector<Index> cell_nodes;
    std::vector<std::string> marker_names;

    // --- distribution: all cells global/owned when serial ---
    Index owned_cell_count = 0; // cells [0, owned) are owned, the rest are ghosts
    std::vector<GlobalIndex> cell_global_ids;
    std::vector<GlobalIndex> node_global_ids;
    std::vector<int> cell_owner_rank;
    std::vector<int> node_owner_rank;

    // --- faces: interior faces first, then boundary faces ---
    Index interior_face_count = 0;
    std::vector<Index> face_node_offsets{0};
    std::vector<Index> face_nodes;      // oriented outward from face_owner
    std::vector<Index> face_owner;      // cell on the side opposite the normal
    std::vector<Index> face_neighbour;  // -1 on a boundary face
    std::vector<Index> face_marker;     // -1 on an interior face
    std::vector<Vec3> face_area_vector; // m^2, normal times area, owner -> neighbour
    std::vector<Vec3> face_centroid;
    // Id of each boundary face (index f - interior_face_count) in the serial mesh's
    // boundary-face order, so that boundary fields are written in global numbering.
    std::vector<GlobalIndex> boundary_face_global_ids;

    // --- cells ---
    std::vector<double> cell_volume; // m^3
    std::vector<Vec3> cell_centroid;
    std::vector<Index> cell_face_offsets{0}; // faces of each cell (CSR)
    std::vector<Index> cell_faces;

    // --- nodes ---
    std::vector<Index> node_cell_offsets{0};
    std::vector<Index> node_cells;

    Index cell_count() const { return Index(cell_types.size()); }
    Index node_count() const { return Index(nodes.size()); }
    Index face_count() const { return Index(face_owner.size()); }
    Index boundary_face_count() const { return face_count() - interior_face_count; }
    std::span<const Index> nodes_of_cell(Index cell) const {
        return {cell_nodes.data() + cell_node_offsets[cell],
                std::size_t(cell_node_offsets[cell + 1] - cell_node_offsets[cell])};
    }
    std::span<const Index> nodes_of_face(Index face) const {
        return {face_nodes.data() + face_node_offsets[face],
                std::size_t(face_node_offsets[face + 1] - face_node_offsets[face])};
    }
    std::span<const Index> faces_of_cell(Index cell) const {
        return {cell_faces.data() + cell_face_offsets[cell],
                std::size_t(cell_face_offsets[cell + 1] - cell_face_offsets[cell])};
    }
    // Bytes held by all the mesh's arrays (capacity), for the memory-per-cell figure.
    std::size_t memory_bytes() const;
    // Marker index by name, -1 when absent.
    Index marker_index(const std::string& marker) const;
};

// Builds faces, geometry and maps from a reader's output (serial mesh: every cell
// owned). Throws on a cell face that is neither shared nor on a marker, on a marker
// face that matches no cell, and on a cell of non-positive volume.
Mesh build_mesh(MeshInput input, const std::string& source_name);

// Builds faces, geometry and maps of a mesh whose cell arrays are filled. Faces that
// touch only ghost cells are not kept; an unmatched face of a ghost cell is dropped
// (its neighbour lives on another rank), an unmatched face of an owned cell must be a
// boundary face. boundary faces are given in the mesh's local node numbering.
// faces_only: the faces and their owner/neighbour cells, no cell-face and node-cell maps
// and no geometry (a renumbering that needs the face graph only).
enum class Connectivity { complete, faces_only };
void build_connectivity(Mesh& mesh, const std::vector<Index>& boundary_face_node_offsets,
                        const std::vector<Index>& boundary_face_nodes,
                        const std::vector<Index>& boundary_face_markers,
                        const std::string& source_name,
                        Connectivity level = Connectivity::complete);

// Recomputes face area vectors, centroids, cell volumes and centroids from the node
// positions (after mesh motion).
void compute_geometry(Mesh& mesh);

} // namespace spinflex
