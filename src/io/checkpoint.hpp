// Checkpoints of cell fields in global numbering, written atomically: the file is
// written under a temporary name, flushed and closed, then renamed over the previous
// checkpoint, so a crash at any moment leaves the last complete checkpoint intact.
// The same file restores on any number of ranks.
#pragma once

#include "io/field_writer.hpp"

#include <map>
#include <string>
#include <vector>

namespace spinflex {

struct CheckpointInfo {
    long long step = 0;
    double time = 0.0;               // s
    double residual_reference = 0.0; // what residuals are measured against (0: none)
    long long solver_iterations = 0; // pseudo-time iterations done (first-order start)
    bool limiter_frozen = false;     // the stored "limiter" field is in use
};

void write_checkpoint(const Communicator& communicator, const DistributedMesh& mesh,
                      const std::string& path, const std::vector<CellField>& fields,
                      const CheckpointInfo& info);

// Reads the named fields for the rank's cells (owned and ghosts); components per cell
// as stored; a name ending in '?' is optional (left out of the result when the file has
// no such field). Collective.
std::map<std::string, std::vector<double>> read_checkpoint(const Communicator& communicator,
                                                           const DistributedMesh& mesh,
                                                           const std::string& path,
                                                           const std::vector<std::string>& names,
                                                           CheckpointInfo& info);

} // namespace spinflex
