#include "flow/cfl_control.hpp"

#include <algorithm>

namespace spinflex {

double CflControl::ramp(long long iteration) const {
    if (iteration >= settings_.ramp_iterations || settings_.ramp_iterations <= 0)
        return settings_.ramp_end;
    return settings_.start +
           (settings_.ramp_end - settings_.start) * double(iteration) / settings_.ramp_iterations;
}

double CflControl::current(long long iteration, bool newton) const {
    if (adapting_ && adapts(newton)) return cfl_;
    return ramp(iteration);
}

void CflControl::observe(long long iteration, double residual, bool second_order, bool newton) {
    const bool comparable = last_residual_ > 0.0 && second_order == last_second_order_;
    last_second_order_ = second_order;
    const double last = last_residual_;
    last_residual_ = residual;
    if (!adapts(newton)) return;
    if (!adapting_) { // the first adaptive iteration ran at the ramp's CFL
        adapting_ = true;
        cfl_ = std::clamp(ramp(iteration), settings_.minimum, settings_.maximum);
        return;
    }
    // The residual reported is that of the state the iteration started from: it answers
    // for the previous update. A change of order (first to second) is not a rise.
    if (!comparable) return;
    if (residual < last) {
        cfl_ *= settings_.growth;
        level_iterations_ = 0;
    } else if (residual > settings_.rise_tolerance * last) {
        cfl_ *= settings_.cut;
        level_iterations_ = 0;
    } else if (++level_iterations_ >= settings_.stall_iterations &&
               settings_.stall_iterations > 0) { // level too long: a creep
        cfl_ *= settings_.cut;
        level_iterations_ = 0;
    }
    cfl_ = std::clamp(cfl_, settings_.minimum, settings_.maximum);
}

void CflControl::restore(double cfl, double last_residual, bool last_second_order,
                         int level_iterations) {
    adapting_ = cfl > 0.0;
    level_iterations_ = level_iterations;
    if (adapting_) cfl_ = std::clamp(cfl, settings_.minimum, settings_.maximum);
    last_residual_ = last_residual;
    last_second_order_ = last_second_order;
}

} // namespace spinflex
