#include "flow/step_start.hpp"

#include <algorithm>
#include <cmath>

namespace spinflex {

int extrapolated_cell_state(const double* u_n, const double* u_nm1, const double* u_nm2,
                            const GasModel& gas, double* start) {
    const Primitive now = primitive(u_n, gas);
    auto acceptable = [&](const double* guess) {
        const Primitive next = primitive(guess, gas);
        return next.density > 0.5 * now.density && next.pressure > 0.5 * now.pressure;
    };
    // The quadratic term, u_n - 2 u_nm1 + u_nm2, is trusted where the history is smooth:
    // not above the last step's change in density and energy (a cell whose levels jump, a
    // near-vacuum cell of a base wake, takes the linear start), or below 1e-4 of the value
    // (a cell that barely moves: there both differences are noise, and the quadratic start
    // is as good; refusing it cost the AGARD wing 4.6 evaluations per step instead of 3.8).
    constexpr double still = 1e-4;
    auto smooth = [&] {
        for (int k : {0, 4}) {
            const double curvature = std::abs(u_n[k] - 2.0 * u_nm1[k] + u_nm2[k]);
            if (!(curvature <= std::max(std::abs(u_n[k] - u_nm1[k]), still * std::abs(u_n[k]))))
                return false;
        }
        return true;
    };
    double guess[5];
    if (u_nm2 && smooth()) {
        for (int k = 0; k < 5; ++k)
            guess[k] = 3.0 * u_n[k] - 3.0 * u_nm1[k] + u_nm2[k];
        if (acceptable(guess)) {
            std::copy(guess, guess + 5, start);
            return 2;
        }
    }
    for (int k = 0; k < 5; ++k)
        guess[k] = 2.0 * u_n[k] - u_nm1[k];
    if (acceptable(guess)) {
        std::copy(guess, guess + 5, start);
        return 1;
    }
    std::copy(u_n, u_n + 5, start);
    return 0;
}

} // namespace spinflex
