// Writes a distributed mesh and its cell and boundary-face fields to one HDF5 file in
// global numbering (collective, parallel HDF5), plus an XDMF file next to it that
// ParaView opens directly (mixed-element volume grid and boundary surface grid).
#pragma once

#include "io/collective_write.hpp"
#include "io/provenance.hpp"
#include "parallel/communicator.hpp"
#include "partition/distributed_mesh.hpp"

#include <span>
#include <string>
#include <vector>

namespace spinflex {

// values: components per local cell (owned cells first; ghosts ignored), or per local
// boundary face for a BoundaryField.
struct CellField {
    std::string name;
    std::span<const double> values;
    int components = 1;
};
using BoundaryField = CellField;

// Writes path (".h5") and the XDMF file path with ".xdmf" instead of ".h5".
FileWriteReport write_solution(const Communicator& communicator, const DistributedMesh& mesh,
                               const std::string& path, const std::vector<CellField>& cell_fields,
                               const std::vector<BoundaryField>& boundary_fields = {},
                               double time = 0.0, const Provenance* provenance = nullptr);

std::string xdmf_path_for(const std::string& h5_path);

} // namespace spinflex
