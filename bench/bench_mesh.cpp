// Mesh benchmark (not a test): read + face build time and memory per cell, METIS
// partition time, and halo-exchange time per call. Run serially for the first two and
// under mpirun for the halo exchange:
//   bench_mesh MESH [--repeat N]         (one rank: read, build, partition)
//   mpirun -np 2 bench_mesh MESH --halo  (halo exchange of a 5-component cell field)
#include "mesh/readers/mesh_reader.hpp"
#include "parallel/communicator.hpp"
#include "partition/distributed_mesh.hpp"

#include "bench_support.hpp"

#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>

using namespace spinflex;
using Clock = std::chrono::steady_clock;

namespace {
double seconds_since(Clock::time_point start) {
    return std::chrono::duration<double>(Clock::now() - start).count();
}
} // namespace

int main(int argc, char** argv) {
    MpiSession mpi(argc, argv);
    const Communicator world = Communicator::world();
    if (argc < 2 || std::strcmp(argv[1], "--help") == 0) {
        if (world.is_root()) std::printf("usage: bench_mesh MESH [--repeat N] [--halo]\n");
        return argc < 2 ? 2 : 0;
    }
    const std::string path = argv[1];
    int repeat = 3;
    bool halo = false;
    for (int i = 2; i < argc; ++i) {
        if (std::strcmp(argv[i], "--repeat") == 0 && i + 1 < argc) repeat = std::stoi(argv[++i]);
        if (std::strcmp(argv[i], "--halo") == 0) halo = true;
    }
    try {
        if (!halo) {
            double best_read = 1e30, best_build = 1e30;
            Mesh mesh;
            for (int r = 0; r < repeat; ++r) {
                auto start = Clock::now();
                MeshInput input = read_mesh_input(path);
                const double read = seconds_since(start);
                start = Clock::now();
                mesh = build_mesh(std::move(input), path);
                best_read = std::min(best_read, read);
                best_build = std::min(best_build, seconds_since(start));
            }
            std::printf("mesh %s: %d cells, %d nodes, %d faces\n", path.c_str(), mesh.cell_count(),
                        mesh.node_count(), mesh.face_count());
            std::printf("read %.3f s + build %.3f s = %.3f s (best of %d); mesh data %.0f "
                        "bytes/cell; peak RSS %.0f MB\n",
                        best_read, best_build, best_read + best_build, repeat,
                        double(mesh.memory_bytes()) / mesh.cell_count(), bench::peak_rss_mb());
            for (int parts : {2, 8, 32}) {
                PartitionReport report;
                partition_cells(mesh, parts, &report);
                std::printf("METIS %2d parts: %.3f s, edge cut %lld, imbalance %.3f\n", parts,
                            report.seconds, report.edge_cut, report.load_imbalance);
            }
            return 0;
        }
        const DistributedMesh distributed = distribute_mesh(world, path);
        const Mesh& mesh = distributed.mesh;
        std::vector<double> field(std::size_t(mesh.cell_count()) * 5, 1.0);
        distributed.cell_halo.exchange(field, 5); // warm-up
        const int calls = 200;
        world.barrier();
        const auto start = Clock::now();
        for (int i = 0; i < calls; ++i)
            distributed.cell_halo.exchange(field, 5);
        world.barrier();
        const double per_call = seconds_since(start) / calls;
        const long long ghosts = world.sum((long long)distributed.cell_halo.ghost_count());
        if (world.is_root())
            std::printf(
                "halo exchange on %d ranks: %lld ghost cells, 5 components: %.1f us per call\n",
                world.size(), ghosts, per_call * 1e6);
    } catch (const std::exception& error) {
        abort_job(error.what());
    }
    return 0;
}
