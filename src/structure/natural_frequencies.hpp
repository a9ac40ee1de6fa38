// Natural frequencies and damping of the aeroelastic system from the eigenvalues of
// the state matrix A: frequency |Im lambda| / 2 pi, damping ratio -Re lambda / |lambda|.
// Each frequency is attributed to the mode whose generalized displacement dominates its
// eigenvector, so both frequencies of a spinning pair are reported with their pair.
#pragma once

#include <Eigen/Dense>

#include <vector>

namespace spinflex {

struct NaturalFrequency {
    double frequency_hz = 0.0;
    double damping_ratio = 0.0;
    int dominant_mode = 0; // 0-based
};

// Oscillatory eigenvalues (Im > 0) ascending in frequency, then the non-oscillatory
// ones (frequency 0).
std::vector<NaturalFrequency> natural_frequencies(const Eigen::MatrixXd& A, int modes);

} // namespace spinflex
