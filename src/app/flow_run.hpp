// The flow part of `spinflex run`: steady or unsteady (dual time) Euler runs on a fixed
// or prescribed-moving mesh, with progress lines, force and residual histories,
// HDF5 + XDMF fields, checkpoints and restart, and divergence handling.
#pragma once

#include "core/yaml_config.hpp"
#include "partition/distributed_mesh.hpp"

#include <string>

namespace spinflex::app {

struct FlowRunPaths {
    std::string name, output_directory, restart_file;
    int progress_every = 10, checkpoint_every = 200;
};

int run_flow(const Communicator& world, DistributedMesh& mesh, const ConfigSection& root,
             const FlowRunPaths& paths);

} // namespace spinflex::app
