// The damped components of a run's modal history (CASE_history.h5, /modal/displacement):
// the samples from a start time on, of the chosen modes, identified together by the matrix
// pencil method (optionally up to an end time: a window of the run). What
// `spinflex damping` prints and the flutter search decides on.
#pragma once

#include "analysis/matrix_pencil.hpp"

#include <limits>
#include <string>
#include <vector>

namespace spinflex::app {

struct HistoryIdentification {
    PencilFit fit;
    std::vector<int> modes; // identified (mode numbers of the structural model)
    double from_s = 0.0, to_s = 0.0;
    int samples = 0;
};

// modes: mode numbers (as /modal mode_numbers) to use, empty: all; the samples with
// from_s <= t <= to_s. Throws Error with the file and what is missing.
HistoryIdentification identify_history(const std::string& path, double from_s,
                                       const std::vector<int>& modes,
                                       const PencilSettings& settings,
                                       double to_s = std::numeric_limits<double>::infinity());

} // namespace spinflex::app
