// spinflex info MESH: counts, markers, volumes and quality checks of a mesh file.
#include "app/commands.hpp"
#include "mesh/quality.hpp"
#include "mesh/readers/mesh_reader.hpp"
#include "parallel/communicator.hpp"

#include <chrono>
#include <cstdio>
#include <memory>

namespace spinflex::app {

Runner add_info_command(CLI::App& app) {
    auto* command = app.add_subcommand(
        "info", "Print counts, markers, volumes and quality of a mesh (.msh, .su2)");
    auto path = std::make_shared<std::string>();
    command->add_option("mesh", *path, "Mesh file (Gmsh MSH 4.1 ASCII/binary or SU2)")->required();
    return [path]() {
        if (!Communicator::world().is_root()) return 0;
        const auto start = std::chrono::steady_clock::now();
        const Mesh mesh = read_mesh(*path);
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const MeshQuality quality = assess(mesh);
        std::printf("mesh             %s (read and built in %.2f s)\n%s", path->c_str(), seconds,
                    format_quality(quality).c_str());
        const bool valid = quality.non_positive_cells == 0 && quality.max_closure_error < 1e-12;
        return valid ? 0 : 1;
    };
}

} // namespace spinflex::app
