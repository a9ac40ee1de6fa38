// Flow-solver benchmark (not a test): throughput of LU-SGS pseudo-iterations (residual +
// gradients + limiter + both sweeps) in cell-iterations per second per core, and the
// memory per cell, on a case mesh from a uniform start at a low CFL number.
//   [mpirun -np N] bench_flow MESH --flux roe|ausm_plus|rusanov --order 1|2 [--iterations K]
#include "core/constants.hpp"
#include "flow/flow_solver.hpp"
#include "flow/gradients.hpp"

#include "bench_support.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

using namespace spinflex;

int main(int argc, char** argv) {
    MpiSession mpi(argc, argv);
    const Communicator world = Communicator::world();
    if (argc < 2 || std::strcmp(argv[1], "--help") == 0) {
        if (world.is_root())
            std::printf("usage: bench_flow MESH [--flux NAME] [--order 1|2] [--iterations K]\n");
        return argc < 2 ? 2 : 0;
    }
    std::string flux = "roe";
    int order = 2, iterations = 20;
    for (int i = 2; i + 1 < argc; ++i) {
        if (std::strcmp(argv[i], "--flux") == 0)
            flux = argv[++i];
        else if (std::strcmp(argv[i], "--order") == 0)
            order = std::stoi(argv[++i]);
        else if (std::strcmp(argv[i], "--iterations") == 0)
            iterations = std::stoi(argv[++i]);
    }
    try {
        DistributedMesh mesh = distribute_mesh(world, argv[1]);
        const double before = world.max(bench::peak_rss_mb());
        FlowSettings settings;
        const double p = 35600.0, T = 236.15, alpha = 2.07 * constants::pi / 180;
        const double rho = p / (settings.gas.gas_constant_J_per_kgK * T);
        const double V = 2.5 * std::sqrt(settings.gas.gamma * p / rho);
        settings.freestream = {rho, {V * std::cos(alpha), 0.0, V * std::sin(alpha)}, p};
        settings.flux = flux;
        settings.order = order;
        settings.boundaries = {{"wall", BoundaryKind::slip_wall},
                               {"farfield", BoundaryKind::farfield}};
        // (a condition for a marker the mesh lacks is an error)
        const auto& markers = mesh.mesh.marker_names;
        if (std::find(markers.begin(), markers.end(), "symmetry") != markers.end())
            settings.boundaries.push_back({"symmetry", BoundaryKind::symmetry});
        FlowSolver solver(world, mesh, settings);
        solver.iterate(1.0); // warm-up (allocations)
        const double after = world.max(bench::peak_rss_mb());
        world.barrier();
        const auto start = std::chrono::steady_clock::now();
        for (int k = 0; k < iterations; ++k)
            solver.iterate(1.0);
        world.barrier();
        const double seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const double cells = double(mesh.global_cell_count);
        // Per rank: owned and ghost cells, faces, gradient-stencil members (the work).
        {
            const Mesh& m = mesh.mesh;
            const std::vector<double> mine{
                double(m.owned_cell_count), double(m.cell_count() - m.owned_cell_count),
                double(m.face_count()), double(node_stencil(m).members.size())};
            const auto all = world.all_gather(mine);
            if (world.is_root() && world.size() > 1)
                for (int r = 0; r < world.size(); ++r)
                    std::printf("  rank %d: %.0f owned cells, %.0f ghost cells, %.0f faces, %.0f "
                                "gradient-stencil members\n",
                                r, all[4 * r], all[4 * r + 1], all[4 * r + 2], all[4 * r + 3]);
        }
        if (world.is_root())
            std::printf("%s order %d on %d rank(s), %.0f cells: %.4f s per iteration, %.3e "
                        "cell-iterations/s per core; "
                        "solver memory %.0f bytes/cell (peak RSS growth of the largest rank)\n",
                        flux.c_str(), order, world.size(), cells, seconds / iterations,
                        cells * iterations / seconds / world.size(),
                        (after - before) * 1048576.0 / (cells / world.size()));
    } catch (const std::exception& error) {
        abort_job(error.what());
    }
    return 0;
}
