// Partition study (not a test): a mesh cut by METIS into many parts, and for each part
// count what a rank of a run on that many ranks would hold and send: owned cells, ghost
// cells (the layer of node neighbours the gradient stencil needs, as
// make_distributed_mesh builds it), neighbouring ranks (messages per halo exchange) and
// the bytes of one state exchange (5 doubles per ghost cell; the gradient exchange sends
// 15). One process; the figures feed the scaling model of docs/scaling.md.
//   bench_partition MESH [--parts 2,4,...]
#include "mesh/readers/mesh_reader.hpp"
#include "parallel/communicator.hpp"
#include "partition/metis_partitioner.hpp"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

using namespace spinflex;

namespace {

struct PartFigures {
    double owned = 0, ghosts = 0, neighbours = 0;
};

// Ghost cells and neighbouring parts of every part.
std::vector<PartFigures> part_figures(const Mesh& mesh, const std::vector<int>& part, int parts) {
    std::vector<Index> offsets(std::size_t(parts) + 1, 0), cells(part.size());
    for (int p : part)
        ++offsets[std::size_t(p) + 1];
    for (int p = 0; p < parts; ++p)
        offsets[std::size_t(p) + 1] += offsets[std::size_t(p)];
    std::vector<Index> next(offsets.begin(), offsets.end() - 1);
    for (Index c = 0; c < Index(part.size()); ++c)
        cells[std::size_t(next[std::size_t(part[std::size_t(c)])]++)] = c;
    std::vector<int> cell_stamp(part.size(), -1), part_stamp(std::size_t(parts), -1);
    std::vector<PartFigures> figures(static_cast<std::size_t>(parts));
    for (int p = 0; p < parts; ++p) {
        PartFigures& f = figures[std::size_t(p)];
        f.owned = double(offsets[std::size_t(p) + 1] - offsets[std::size_t(p)]);
        for (Index k = offsets[std::size_t(p)]; k < offsets[std::size_t(p) + 1]; ++k)
            for (Index node : mesh.nodes_of_cell(cells[std::size_t(k)]))
                for (Index m = mesh.node_cell_offsets[node]; m < mesh.node_cell_offsets[node + 1];
                     ++m) {
                    const Index d = mesh.node_cells[m];
                    const int q = part[std::size_t(d)];
                    if (q == p || cell_stamp[std::size_t(d)] == p) continue;
                    cell_stamp[std::size_t(d)] = p;
                    f.ghosts += 1;
                    if (part_stamp[std::size_t(q)] != p)
                        part_stamp[std::size_t(q)] = p, f.neighbours += 1;
                }
    }
    return figures;
}

} // namespace

int main(int argc, char** argv) {
    MpiSession mpi(argc, argv);
    if (argc < 2 || std::strcmp(argv[1], "--help") == 0) {
        std::printf("usage: bench_partition MESH [--parts 2,4,...] (default 2,4,8,...,1024)\n");
        return argc < 2 ? 2 : 0;
    }
    std::vector<int> counts{2, 4, 8, 16, 32, 64, 128, 256, 512, 1024};
    for (int i = 2; i + 1 < argc; ++i)
        if (std::strcmp(argv[i], "--parts") == 0) {
            counts.clear();
            std::stringstream list(argv[++i]);
            for (std::string item; std::getline(list, item, ',');)
                counts.push_back(std::stoi(item));
        }
    try {
        const Mesh mesh = build_mesh(read_mesh_input(argv[1]), argv[1]);
        std::printf("mesh %s: %d cells, %d nodes\n", argv[1], mesh.cell_count(), mesh.node_count());
        std::printf("%6s %10s %9s %13s %13s %11s %11s %14s %10s %8s\n", "parts", "cells/part",
                    "imbalance", "ghosts/owned", "ghosts/owned", "neighbours", "neighbours",
                    "state exchange", "edge cut", "METIS");
        std::printf("%6s %10s %9s %13s %13s %11s %11s %14s %10s %8s\n", "", "(mean)", "", "(mean)",
                    "(largest)", "(mean)", "(largest)", "KB (largest)", "faces", "s");
        for (int parts : counts) {
            if (parts < 2 || parts > mesh.cell_count()) continue;
            PartitionReport report;
            const std::vector<int> part = partition_cells(mesh, parts, &report);
            const std::vector<PartFigures> figures = part_figures(mesh, part, parts);
            double ratio_sum = 0, ratio_max = 0, neighbours_sum = 0, neighbours_max = 0,
                   ghosts_max = 0;
            for (const PartFigures& f : figures) {
                const double ratio = f.owned > 0 ? f.ghosts / f.owned : 0.0;
                ratio_sum += ratio, ratio_max = std::max(ratio_max, ratio);
                neighbours_sum += f.neighbours,
                    neighbours_max = std::max(neighbours_max, f.neighbours);
                ghosts_max = std::max(ghosts_max, f.ghosts);
            }
            std::printf("%6d %10.0f %9.3f %13.3f %13.3f %11.1f %11.0f %14.1f %10lld %8.2f\n", parts,
                        double(mesh.cell_count()) / parts, report.load_imbalance, ratio_sum / parts,
                        ratio_max, neighbours_sum / parts, neighbours_max,
                        ghosts_max * 5 * 8 / 1024.0, report.edge_cut, report.seconds);
            std::fflush(stdout);
        }
    } catch (const std::exception& error) {
        std::fprintf(stderr, "bench_partition: %s\n", error.what());
        return 1;
    }
    return 0;
}
