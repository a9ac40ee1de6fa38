#include "structure/natural_frequencies.hpp"

#include "core/constants.hpp"

#include <algorithm>

namespace spinflex {

std::vector<NaturalFrequency> natural_frequencies(const Eigen::MatrixXd& A, int modes) {
    const Eigen::EigenSolver<Eigen::MatrixXd> solver(A);
    const Eigen::VectorXcd lambda = solver.eigenvalues();
    const Eigen::MatrixXcd vectors = solver.eigenvectors();
    const double scale = std::max(1.0, lambda.cwiseAbs().maxCoeff());
    std::vector<NaturalFrequency> result;
    for (int i = 0; i < lambda.size(); ++i) {
        const std::complex<double> l = lambda[i];
        const bool oscillatory = l.imag() > 1e-9 * scale;
        const bool real_root = std::abs(l.imag()) <= 1e-9 * scale;
        if (!oscillatory && !real_root) continue; // the conjugate of an oscillatory one
        NaturalFrequency f;
        f.frequency_hz = oscillatory ? l.imag() / (2.0 * constants::pi) : 0.0;
        f.damping_ratio = std::abs(l) > 0 ? -l.real() / std::abs(l) : 0.0;
        int dominant = 0;
        vectors.col(i).head(modes).cwiseAbs().maxCoeff(&dominant);
        f.dominant_mode = dominant;
        result.push_back(f);
    }
    std::stable_sort(result.begin(), result.end(),
                     [](const NaturalFrequency& a, const NaturalFrequency& b) {
                         if ((a.frequency_hz > 0) != (b.frequency_hz > 0))
                             return a.frequency_hz > 0;
                         return a.frequency_hz < b.frequency_hz;
                     });
    return result;
}

} // namespace spinflex
