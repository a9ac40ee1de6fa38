// spinflex partition MESH --parts N -o FILE.h5: METIS partition written for large runs.
#include "app/commands.hpp"
#include "mesh/readers/mesh_reader.hpp"
#include "parallel/communicator.hpp"
#include "partition/partition_file.hpp"

#include <cstdio>
#include <memory>

namespace spinflex::app {

Runner add_partition_command(CLI::App& app) {
    struct Options {
        std::string mesh, output;
        int parts = 2;
    };
    auto options = std::make_shared<Options>();
    auto* command = app.add_subcommand(
        "partition", "Partition a mesh with METIS into an HDF5 file that each rank "
                     "of a run reads its part of");
    command->add_option("mesh", options->mesh, "Mesh file (.msh, .su2)")->required();
    command->add_option("--parts,-n", options->parts, "Number of parts (= MPI ranks of the run)")
        ->check(CLI::PositiveNumber);
    command->add_option("-o,--output", options->output, "Output partition file (.h5)")->required();
    return [options]() {
        if (!Communicator::world().is_root()) return 0;
        const Mesh mesh = read_mesh(options->mesh);
        PartitionReport report;
        const auto cell_part = partition_cells(mesh, options->parts, &report);
        write_partition_file(options->output, split_mesh(mesh, cell_part, options->parts), report,
                             options->mesh);
        std::printf(
            "partitioned %d cells into %d parts: edge cut %lld faces, load imbalance %.3f, %.2f s\n"
            "wrote %s\n",
            mesh.cell_count(), options->parts, report.edge_cut, report.load_imbalance,
            report.seconds, options->output.c_str());
        return 0;
    };
}

} // namespace spinflex::app
