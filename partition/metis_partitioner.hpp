// METIS k-way partitioning of the cell dual graph (cells joined by interior faces).
#pragma once

#include "mesh/mesh.hpp"

#include <vector>

namespace spinflex {

struct PartitionReport {
    int parts = 1;
    long long edge_cut = 0;      // interior faces between parts
    double load_imbalance = 1.0; // largest part / mean part size
    double seconds = 0.0;
};

// Part (0..parts-1) of every cell of a serial mesh. Deterministic (fixed seed).
std::vector<int> partition_cells(const Mesh& mesh, int parts, PartitionReport* report = nullptr);

} // namespace spinflex
