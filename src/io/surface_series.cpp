#include "io/surface_series.hpp"

#include "core/error.hpp"
#include "io/collective_write.hpp"
#include "io/hdf5_file.hpp"
#include "io/topology_writer.hpp"
#include "io/xdmf_writer.hpp"
#include "mesh/quality.hpp"

#include <cstdio>
#include <filesystem>

namespace spinflex {

SurfaceSeries::SurfaceSeries(const Communicator& communicator, const DistributedMesh& distributed,
                             std::string directory, std::string name, std::string marker)
    : communicator_(communicator), distributed_(distributed), directory_(std::move(directory)),
      name_(std::move(name)) {
    const Mesh& mesh = distributed_.mesh;
    xdmf_path_ = (std::filesystem::path(directory_) / (name_ + "_surface.xdmf")).string();
    // Rows of the marker's faces: their rank among all ranks' marker faces in global
    // boundary-face order (partition independent).
    std::vector<double> used(std::size_t(distributed_.global_boundary_face_count), 0.0);
    for (Index b = 0; b < mesh.boundary_face_count(); ++b) {
        const Index f = mesh.interior_face_count + b;
        if (!marker_matches(mesh.marker_names[mesh.face_marker[f]], marker)) continue;
        faces_.push_back(f);
        used[std::size_t(mesh.boundary_face_global_ids[b])] = 1.0;
    }
    communicator_.sum_in_place(used);
    std::vector<std::int64_t> row_of(used.size(), -1);
    for (std::size_t k = 0; k < used.size(); ++k)
        if (used[k] > 0.0) row_of[k] = global_faces_++;
    for (Index f : faces_)
        face_rows_.push_back(
            row_of[std::size_t(mesh.boundary_face_global_ids[f - mesh.interior_face_count])]);
    if (global_faces_ == 0) throw Error("surface series: no face of marker '" + marker + "'");
}

std::string SurfaceSeries::snapshot_path(long long step) const {
    char file[64];
    std::snprintf(file, sizeof file, "_surface_%06lld.h5", step);
    return (std::filesystem::path(directory_) / (name_ + file)).string();
}

void SurfaceSeries::write(long long step, double time,
                          const std::vector<BoundaryField>& face_fields,
                          const std::vector<CellField>& node_fields, const Provenance& provenance) {
    const Mesh& mesh = distributed_.mesh;
    const std::string path = snapshot_path(step);
    XdmfGrid grid;
    write_parallel_file(communicator_, path, [&](Hdf5File& file) {
        write_node_field(communicator_, distributed_, file, "/mesh/nodes",
                         std::span<const double>(reinterpret_cast<const double*>(mesh.nodes.data()),
                                                 mesh.nodes.size() * 3),
                         3);
        const bool serial = mesh.cell_global_ids.empty();
        TopologyRecords records;
        for (Index f : faces_) {
            records.begin(mesh.nodes_of_face(f).size() == 3 ? 4 : 5); // XDMF Triangle, Quad
            for (Index n : mesh.nodes_of_face(f))
                records.add(serial ? n : mesh.node_global_ids[n]);
            records.end();
        }
        grid = XdmfGrid{"wall",
                        global_faces_,
                        0,
                        distributed_.global_node_count,
                        "/surface/topology",
                        "/mesh/nodes",
                        {},
                        std::filesystem::path(path).filename().string(),
                        time};
        grid.topology_length = write_topology(communicator_, file, "/surface/topology",
                                              global_faces_, face_rows_, records);
        for (const BoundaryField& field : face_fields) {
            std::vector<double> values;
            for (Index f : faces_)
                for (int k = 0; k < field.components; ++k)
                    values.push_back(
                        field.values[std::size_t(f - mesh.interior_face_count) * field.components +
                                     k]);
            file.write_rows<double>("/surface/" + field.name, std::size_t(global_faces_),
                                    std::size_t(field.components), face_rows_, values);
            grid.attributes.push_back(
                {field.name, "/surface/" + field.name, field.components, false});
        }
        for (const CellField& field : node_fields) {
            write_node_field(communicator_, distributed_, file, "/nodes/" + field.name,
                             field.values, field.components);
            grid.attributes.push_back({field.name, "/nodes/" + field.name, field.components, true});
        }
        file.write_attribute("/", "time", time);
        file.write_attribute("/", "step", step);
        write_provenance(file, provenance);
    });
    if (communicator_.is_root()) {
        snapshots_.push_back(grid);
        write_xdmf_series(xdmf_path_, snapshots_);
    }
    communicator_.barrier();
}

void SurfaceSeries::resume(long long step) {
    // The snapshots of the earlier run, as far as this restart goes: their grids are those
    // this run writes (same mesh, same fields), with their own times.
    if (!communicator_.is_root()) return;
    snapshots_.clear();
    for (long long k = 0; k <= step; ++k) {
        const std::string path = snapshot_path(k);
        if (!std::filesystem::exists(path)) continue;
        Hdf5File file(path, Hdf5Mode::read);
        XdmfGrid grid{"wall",
                      global_faces_,
                      (long long)file.shape("/surface/topology")[0],
                      distributed_.global_node_count,
                      "/surface/topology",
                      "/mesh/nodes",
                      {},
                      std::filesystem::path(path).filename().string(),
                      file.read_double_attribute("/", "time")};
        for (const std::string& name : file.members("/surface"))
            if (name != "topology") {
                const auto shape = file.shape("/surface/" + name);
                grid.attributes.push_back(
                    {name, "/surface/" + name, shape.size() == 2 ? int(shape[1]) : 1, false});
            }
        for (const std::string& name : file.members("/nodes")) {
            const auto shape = file.shape("/nodes/" + name);
            grid.attributes.push_back(
                {name, "/nodes/" + name, shape.size() == 2 ? int(shape[1]) : 1, true});
        }
        snapshots_.push_back(grid);
    }
}

} // namespace spinflex
