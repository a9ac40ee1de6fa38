// XDMF 3 description of a spinflex solution file: a mixed-element volume grid and a
// boundary surface grid whose arrays live in the HDF5 file.
#pragma once

#include <string>
#include <vector>

namespace spinflex {

struct XdmfAttribute {
    std::string name, dataset;
    int components = 1;
};

struct XdmfGrid {
    std::string name;
    long long elements = 0, topology_length = 0, nodes = 0;
    std::string topology_dataset, nodes_dataset;
    std::vector<XdmfAttribute> attributes;
};

void write_xdmf(const std::string& xdmf_path, const std::string& h5_file_name, double time,
                const std::vector<XdmfGrid>& grids);

} // namespace spinflex
