#include "io/field_writer.hpp"

#include "core/error.hpp"
#include "io/collective_write.hpp"
#include "io/hdf5_file.hpp"
#include "io/topology_writer.hpp"
#include "io/xdmf_writer.hpp"

#include <filesystem>

namespace spinflex {

std::string xdmf_path_for(const std::string& h5_path) {
    std::filesystem::path path(h5_path);
    return path.replace_extension(".xdmf").string();
}

FileWriteReport write_solution(const Communicator& communicator, const DistributedMesh& distributed,
                               const std::string& path, const std::vector<CellField>& cell_fields,
                               const std::vector<BoundaryField>& boundary_fields, double time,
                               const Provenance* provenance) {
    const Mesh& mesh = distributed.mesh;
    const bool serial_mesh = mesh.cell_global_ids.empty();
    XdmfGrid volume, surface;
    const FileWriteReport report = write_parallel_file(communicator, path, [&](Hdf5File& file) {
        // Nodes: written by their owner.
        write_node_field(communicator, distributed, file, "/mesh/nodes",
                         std::span<const double>(reinterpret_cast<const double*>(mesh.nodes.data()),
                                                 mesh.nodes.size() * 3),
                         3);

        auto global_node = [&](Index n) {
            return serial_mesh ? GlobalIndex(n) : mesh.node_global_ids[n];
        };
        const Index owned = mesh.owned_cell_count;
        std::vector<std::int64_t> cell_ids(owned);
        TopologyRecords cells;
        cells.reserve(std::size_t(owned), std::size_t(owned + mesh.cell_node_offsets[owned]));
        for (Index c = 0; c < owned; ++c) {
            cell_ids[c] = serial_mesh ? c : mesh.cell_global_ids[c];
            cells.begin(xdmf_code(mesh.cell_types[c]));
            for (Index n : mesh.nodes_of_cell(c))
                cells.add(global_node(n));
            cells.end();
        }
        volume = XdmfGrid{"volume",
                          distributed.global_cell_count,
                          0,
                          distributed.global_node_count,
                          "/mesh/topology",
                          "/mesh/nodes",
                          {},
                          {},
                          time};
        volume.topology_length = write_topology(communicator, file, "/mesh/topology",
                                                distributed.global_cell_count, cell_ids, cells);

        const Index boundary = mesh.boundary_face_count();
        std::vector<std::int64_t> face_ids(boundary);
        TopologyRecords faces;
        std::vector<double> markers(boundary);
        for (Index b = 0; b < boundary; ++b) {
            const Index f = mesh.interior_face_count + b;
            face_ids[b] = mesh.boundary_face_global_ids[b];
            faces.begin(mesh.nodes_of_face(f).size() == 3 ? 4 : 5); // XDMF Triangle, Quadrilateral
            for (Index n : mesh.nodes_of_face(f))
                faces.add(global_node(n));
            faces.end();
            markers[b] = mesh.face_marker[f];
        }
        surface = XdmfGrid{"boundary",
                           distributed.global_boundary_face_count,
                           0,
                           distributed.global_node_count,
                           "/boundary/topology",
                           "/mesh/nodes",
                           {},
                           {},
                           time};
        surface.topology_length =
            write_topology(communicator, file, "/boundary/topology",
                           distributed.global_boundary_face_count, face_ids, faces);
        file.write_rows<double>("/boundary/marker",
                                std::size_t(distributed.global_boundary_face_count), 1, face_ids,
                                markers);
        surface.attributes.push_back({"marker", "/boundary/marker", 1});

        for (const CellField& field : cell_fields) {
            const std::string name = "/cells/" + field.name;
            file.write_rows<double>(name, std::size_t(distributed.global_cell_count),
                                    std::size_t(field.components), cell_ids,
                                    field.values.first(std::size_t(owned) * field.components));
            volume.attributes.push_back({field.name, name, field.components});
        }
        for (const BoundaryField& field : boundary_fields) {
            const std::string name = "/boundary/" + field.name;
            file.write_rows<double>(name, std::size_t(distributed.global_boundary_face_count),
                                    std::size_t(field.components), face_ids,
                                    field.values.first(std::size_t(boundary) * field.components));
            surface.attributes.push_back({field.name, name, field.components});
        }
        file.write_attribute("/", "time", time);
        if (provenance) write_provenance(file, *provenance);
        file.write_strings("/mesh/marker_names",
                           mesh.marker_names); // collective, same on every rank
    });
    if (communicator.is_root())
        write_xdmf(xdmf_path_for(path), std::filesystem::path(path).filename().string(), time,
                   {volume, surface});
    communicator.barrier();
    return report;
}

} // namespace spinflex
