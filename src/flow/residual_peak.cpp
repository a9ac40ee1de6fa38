// FlowSolver::largest_density_residual: where the residual of a stalled step or an
// unconverged steady run sits, named by cell, place and state (the run's log prints it).
#include "flow/flow_solver.hpp"

#include <cmath>

namespace spinflex {

ResidualPeak FlowSolver::largest_density_residual() const {
    const Mesh& mesh = distributed_.mesh;
    auto global = [&](Index i) {
        return mesh.cell_global_ids.empty() ? GlobalIndex(i) : mesh.cell_global_ids[i];
    };
    Index largest = -1;
    double value = -1.0;
    for (Index i = 0; i < mesh.owned_cell_count; ++i) {
        const double r = std::abs(residual_[std::size_t(i) * 5]) / mesh.cell_volume[i];
        if (r > value || (r == value && global(i) < global(largest))) value = r, largest = i;
    }
    std::vector<double> mine;
    if (largest >= 0) {
        const Primitive q = to_primitive(&primitives_[std::size_t(largest) * 5]);
        const double mach = norm(q.velocity) / sound_speed(q, settings_.gas);
        const Vec3& x = mesh.cell_centroid[largest];
        mine = {value, double(global(largest)), x.x, x.y, x.z, q.density, q.pressure, mach};
    }
    const std::vector<double> all = communicator_.all_gather(mine);
    ResidualPeak peak;
    const double rms = density_residual_rms();
    for (std::size_t k = 0; k + 8 <= all.size(); k += 8) {
        const bool larger = all[k] > peak.density_residual ||
                            (all[k] == peak.density_residual && all[k + 1] < double(peak.cell));
        if (peak.cell < 0 || larger)
            peak = {all[k],
                    rms,
                    GlobalIndex(all[k + 1]),
                    {all[k + 2], all[k + 3], all[k + 4]},
                    all[k + 5],
                    all[k + 6],
                    all[k + 7]};
    }
    return peak;
}

} // namespace spinflex
