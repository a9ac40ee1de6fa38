#include "io/checkpoint.hpp"

#include "core/collective_error.hpp"
#include "io/hdf5_file.hpp"

#include <filesystem>

namespace spinflex {

void write_checkpoint(const Communicator& communicator, const DistributedMesh& distributed,
                      const std::string& path, const std::vector<CellField>& fields,
                      const CheckpointInfo& info) {
    const Mesh& mesh = distributed.mesh;
    const std::string temporary = path + ".tmp";
    {
        Hdf5File file(temporary, Hdf5Mode::create, true);
        std::vector<std::int64_t> rows(mesh.owned_cell_count);
        for (Index c = 0; c < mesh.owned_cell_count; ++c)
            rows[c] = mesh.cell_global_ids.empty() ? c : mesh.cell_global_ids[c];
        for (const CellField& field : fields)
            file.write_rows<double>(
                "/fields/" + field.name, std::size_t(distributed.global_cell_count),
                std::size_t(field.components), rows,
                field.values.first(std::size_t(mesh.owned_cell_count) * field.components));
        file.write_attribute("/", "step", info.step);
        file.write_attribute("/", "time", info.time);
        file.write_attribute("/", "residual_reference", info.residual_reference);
        file.write_attribute("/", "solver_iterations", info.solver_iterations);
        file.write_attribute("/", "limiter_frozen", (long long)info.limiter_frozen);
        file.write_attribute("/", "global_cell_count", (long long)distributed.global_cell_count);
        file.flush();
    }
    communicator.barrier();
    std::string failure;
    if (communicator.is_root()) {
        std::error_code error;
        std::filesystem::rename(temporary, path, error); // atomic on POSIX file systems
        if (error) failure = path + ": cannot move checkpoint into place: " + error.message();
    }
    communicator.broadcast(failure);
    if (!failure.empty()) throw CollectiveError(failure);
}

std::map<std::string, std::vector<double>> read_checkpoint(const Communicator& communicator,
                                                           const DistributedMesh& distributed,
                                                           const std::string& path,
                                                           const std::vector<std::string>& names,
                                                           CheckpointInfo& info) {
    const Mesh& mesh = distributed.mesh;
    Hdf5File file(path, Hdf5Mode::read);
    if (file.read_integer_attribute("/", "global_cell_count") != distributed.global_cell_count)
        throw Error(path + ": checkpoint of another mesh (cell count differs)");
    info.step = file.read_integer_attribute("/", "step");
    info.time = file.read_double_attribute("/", "time");
    info.residual_reference = file.read_double_attribute("/", "residual_reference");
    // Checkpoints written before these existed: counted iterations = step, live limiter.
    info.solver_iterations = file.has_attribute("/", "solver_iterations")
                                 ? file.read_integer_attribute("/", "solver_iterations")
                                 : info.step;
    info.limiter_frozen = file.has_attribute("/", "limiter_frozen") &&
                          file.read_integer_attribute("/", "limiter_frozen") != 0;
    std::vector<std::int64_t> rows(mesh.cell_count());
    for (Index c = 0; c < mesh.cell_count(); ++c)
        rows[c] = mesh.cell_global_ids.empty() ? c : mesh.cell_global_ids[c];
    std::map<std::string, std::vector<double>> result;
    for (std::string name : names) {
        const bool optional = !name.empty() && name.back() == '?';
        if (optional) name.pop_back();
        if (optional && !file.exists("/fields/" + name)) continue;
        result[name] = file.read_rows<double>("/fields/" + name, rows);
    }
    (void)communicator;
    return result;
}

} // namespace spinflex
