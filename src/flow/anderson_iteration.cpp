// Anderson acceleration of the steady solver's frozen phase (FlowSettings::anderson_depth):
// the state after a pseudo-time iteration - and, when the limiter is refrozen after every
// iteration, the limiter factors with it, since the limiter then moves with the iteration
// and the two converge together - replaced by Anderson's combination of the latest
// iterations (flow/linear/anderson.hpp). The conservative unknowns are weighed by their
// free-stream scales, the limiter factors (dimensionless, 0-1) as they are, so that a
// change of either by its own size counts alike.
#include "flow/flow_solver.hpp"

#include <algorithm>

namespace spinflex {

void FlowSolver::make_acceleration(bool with_limiter) {
    const FlowVector scale = conservative_scales(settings_.freestream, settings_.gas);
    std::vector<double> weight(with_limiter ? 10 : 5, 1.0); // a cell's entries
    for (std::size_t k = 0; k < 5; ++k)
        weight[k] = 1.0 / scale[k];
    anderson_ = std::make_unique<AndersonAcceleration>(
        settings_.anderson_depth, std::move(weight),
        [this](std::span<double> values) { communicator_.sum_in_place(values); });
    anderson_with_limiter_ = with_limiter;
}

bool FlowSolver::accelerate(const std::vector<double>& started_from,
                            const std::vector<double>& limiter_started_from) {
    const std::size_t owned = std::size_t(distributed_.mesh.owned_cell_count);
    const bool with_limiter = !limiter_started_from.empty();
    if (!anderson_ || anderson_with_limiter_ != with_limiter) make_acceleration(with_limiter);
    // Per cell its 5 conservative unknowns, then its 5 limiter factors (with_limiter).
    const std::size_t per_cell = with_limiter ? 10 : 5;
    std::vector<double> x(owned * per_cell), next(owned * per_cell);
    for (std::size_t i = 0; i < owned; ++i)
        for (std::size_t k = 0; k < 5; ++k) {
            x[per_cell * i + k] = started_from[5 * i + k];
            next[per_cell * i + k] = state_[5 * i + k];
            if (with_limiter) {
                x[per_cell * i + 5 + k] = limiter_started_from[5 * i + k];
                next[per_cell * i + 5 + k] = frozen_limiter_[5 * i + k];
            }
        }
    anderson_->accelerate(x, next);
    // An extrapolation through a shock can overshoot where the iteration would not: such a
    // state is refused, and the history that produced it forgotten.
    bool refused = false;
    for (std::size_t i = 0; i < owned && !refused; ++i) {
        const Primitive mapped = primitive(&state_[5 * i], settings_.gas);
        const Primitive accelerated = primitive(&next[per_cell * i], settings_.gas);
        refused = !(accelerated.density >= 0.5 * mapped.density &&
                    accelerated.pressure >= 0.5 * mapped.pressure);
    }
    if (communicator_.any(refused)) {
        anderson_->reset();
        return false;
    }
    for (std::size_t i = 0; i < owned; ++i)
        for (std::size_t k = 0; k < 5; ++k) {
            state_[5 * i + k] = next[per_cell * i + k];
            if (with_limiter)
                frozen_limiter_[5 * i + k] = std::clamp(next[per_cell * i + 5 + k], 0.0, 1.0);
        }
    surface_current_ = false;
    return true;
}

void FlowSolver::restore_acceleration(AndersonHistory history, bool with_limiter) {
    if (settings_.anderson_depth <= 0 || history.vectors.empty()) return;
    make_acceleration(with_limiter);
    anderson_->restore(std::move(history));
}

} // namespace spinflex
