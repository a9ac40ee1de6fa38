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
    const std::size_t unknowns = std::size_t(distributed_.mesh.owned_cell_count) * 5;
    const FlowVector scale = conservative_scales(settings_.freestream, settings_.gas);
    std::vector<double> weight(unknowns * (with_limiter ? 2 : 1), 1.0);
    for (std::size_t e = 0; e < unknowns; ++e)
        weight[e] = 1.0 / scale[e % 5];
    anderson_ = std::make_unique<AndersonAcceleration>(
        settings_.anderson_depth, std::move(weight),
        [this](std::span<double> values) { communicator_.sum_in_place(values); });
    anderson_with_limiter_ = with_limiter;
}

bool FlowSolver::accelerate(const std::vector<double>& started_from,
                            const std::vector<double>& limiter_started_from) {
    const std::size_t owned = std::size_t(distributed_.mesh.owned_cell_count);
    const std::size_t unknowns = owned * 5;
    const bool with_limiter = !limiter_started_from.empty();
    if (!anderson_ || anderson_with_limiter_ != with_limiter) make_acceleration(with_limiter);
    std::vector<double> x(started_from.begin(), started_from.begin() + std::ptrdiff_t(unknowns));
    std::vector<double> next(state_.begin(), state_.begin() + std::ptrdiff_t(unknowns));
    if (with_limiter) {
        x.insert(x.end(), limiter_started_from.begin(), limiter_started_from.end());
        next.insert(next.end(), frozen_limiter_.begin(), frozen_limiter_.end());
    }
    anderson_->accelerate(x, next);
    // An extrapolation through a shock can overshoot where the iteration would not: such a
    // state is refused, and the history that produced it forgotten.
    bool refused = false;
    for (std::size_t i = 0; i < owned && !refused; ++i) {
        const Primitive mapped = primitive(&state_[5 * i], settings_.gas);
        const Primitive accelerated = primitive(&next[5 * i], settings_.gas);
        refused = !(accelerated.density >= 0.5 * mapped.density &&
                    accelerated.pressure >= 0.5 * mapped.pressure);
    }
    if (communicator_.any(refused)) {
        anderson_->reset();
        return false;
    }
    std::copy(next.begin(), next.begin() + std::ptrdiff_t(unknowns), state_.begin());
    if (with_limiter)
        for (std::size_t e = 0; e < unknowns; ++e)
            frozen_limiter_[e] = std::clamp(next[unknowns + e], 0.0, 1.0);
    surface_current_ = false;
    return true;
}

AndersonHistory FlowSolver::acceleration_history() const {
    return anderson_ ? anderson_->history() : AndersonHistory{};
}

void FlowSolver::restore_acceleration(AndersonHistory history, bool with_limiter) {
    if (settings_.anderson_depth <= 0 || history.vectors.empty()) return;
    make_acceleration(with_limiter);
    anderson_->restore(std::move(history));
}

} // namespace spinflex
