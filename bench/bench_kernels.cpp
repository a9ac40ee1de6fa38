// Kernel benchmark (not a test): the gradient module's passes and the numerical fluxes on
// one process, the cost of each per stencil member or face, best of many repeats (the passes take milliseconds, so a best
// of 50 is stable where whole iterations on this kind of machine vary by 30 %):
// the least-squares coefficients (every step of a moving mesh), the stencil pass without
// and with the limiter's bounds, and the Venkatakrishnan limiter. The field is the
// missile's free stream with a smooth perturbation and a jump, so that the limiter acts
// on some cells. A checksum of each pass's output tells whether two binaries give the
// same bits.
//   bench_kernels MESH [--repeats N]   (one process, no mpirun)
#include "core/error.hpp"
#include "flow/flux/flux.hpp"
#include "flow/gradients.hpp"
#include "partition/distributed_mesh.hpp"

#include "bench_support.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <limits>
#include <string>

using namespace spinflex;

namespace {
double best_seconds(int repeats, const std::function<void()>& pass) {
    double best = std::numeric_limits<double>::infinity();
    for (int r = 0; r < repeats; ++r) {
        const auto start = std::chrono::steady_clock::now();
        pass();
        best = std::min(
            best, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
    return best;
}

template <class T> double checksum(const std::vector<T>& values) {
    double sum = 0.0;
    for (std::size_t i = 0; i < values.size(); ++i)
        sum += double(values[i]) * double(1 + i % 7);
    return sum;
}
} // namespace

int main(int argc, char** argv) {
    MpiSession mpi(argc, argv);
    if (argc < 2 || std::strcmp(argv[1], "--help") == 0) {
        std::printf("usage: bench_kernels MESH [--repeats N]\n"
                    "  times the gradient module's passes on the whole mesh (one process)\n");
        return argc < 2 ? 2 : 0;
    }
    int repeats = 50;
    for (int i = 2; i + 1 < argc; ++i)
        if (std::strcmp(argv[i], "--repeats") == 0) repeats = std::stoi(argv[++i]);
    try {
        // One rank's distributed mesh: the cells in the solver's (reverse Cuthill-McKee)
        // order, so that the passes see a run's memory locality.
        DistributedMesh distributed = distribute_mesh(Communicator::world(), argv[1]);
        if (Communicator::world().size() != 1) throw Error("bench_kernels runs on one process");
        const Mesh& mesh = distributed.mesh;
        GradientStencil stencil = node_stencil(mesh);
        const double members = double(stencil.members.size());
        // rho, u, v, w, p: the M 2.5 free stream, a smooth wave and a jump across x = 2 m.
        std::vector<double> q(std::size_t(mesh.cell_count()) * 5);
        for (Index c = 0; c < mesh.cell_count(); ++c) {
            const Vec3& x = mesh.cell_centroid[c];
            const double wave = 0.1 * std::sin(3.0 * x.x + 2.0 * x.y) * std::cos(1.5 * x.z);
            const double jump = x.x > 2.0 ? 1.3 : 1.0;
            double* p = &q[std::size_t(c) * 5];
            p[0] = 0.525 * (1.0 + wave) * jump, p[1] = 770.0 * (1.0 - 0.5 * wave);
            p[2] = 3.0 * wave, p[3] = 27.8 + 10.0 * wave, p[4] = 35600.0 * (1.0 + wave) * jump;
        }
        std::vector<double> ghosts(std::size_t(mesh.boundary_face_count()) * 5);
        for (Index b = 0; b < mesh.boundary_face_count(); ++b)
            std::copy_n(&q[std::size_t(mesh.face_owner[mesh.interior_face_count + b]) * 5], 5,
                        &ghosts[std::size_t(b) * 5]);
        const double reference[5] = {0.525, 770.0, 770.0, 770.0, 35600.0};
        const std::vector<double> scales = venkatakrishnan_scales(mesh, 5.0);
        std::vector<double> gradients, bounds, limited, factors;

        const double coefficients_s = best_seconds(
            std::max(repeats / 5, 3), [&] { compute_least_squares_coefficients(mesh, stencil); });
        const double gradients_s = best_seconds(repeats, [&] {
            least_squares_gradients(mesh, stencil, q, ghosts, gradients, nullptr);
        });
        const double plain_checksum = checksum(gradients);
        const double bounds_s = best_seconds(repeats, [&] {
            least_squares_gradients(mesh, stencil, q, ghosts, gradients, &bounds);
        });
        const double limiter_s = best_seconds(repeats, [&] {
            limited = gradients;
            limit_gradients(mesh, Limiter::venkatakrishnan, scales, reference, q, bounds, limited,
                            &factors, false);
        });
        const double limited_checksum = checksum(limited);
        const double copy_s = best_seconds(repeats, [&] { limited = gradients; });
        std::size_t limited_count = 0;
        for (double f : factors)
            limited_count += f < 1.0;
        std::printf("%s: %d cells, %.0f stencil members (%.1f per cell); best of %d\n", argv[1],
                    int(mesh.cell_count()), members, members / double(mesh.cell_count()), repeats);
        std::printf("  least-squares coefficients  %8.3f ms  %6.2f ns/member  checksum %.17g\n",
                    1e3 * coefficients_s, 1e9 * coefficients_s / members,
                    checksum(stencil.coefficients));
        std::printf("  gradients                   %8.3f ms  %6.2f ns/member  checksum %.17g\n",
                    1e3 * gradients_s, 1e9 * gradients_s / members, plain_checksum);
        std::printf("  gradients and bounds        %8.3f ms  %6.2f ns/member  checksum %.17g\n",
                    1e3 * bounds_s, 1e9 * bounds_s / members,
                    checksum(gradients) + checksum(bounds));
        std::printf("  Venkatakrishnan limiter     %8.3f ms  (%zu of %zu factors below 1)  "
                    "checksum %.17g\n",
                    1e3 * std::max(limiter_s - copy_s, 0.0), limited_count, factors.size(),
                    limited_checksum);
        // The numerical fluxes over the interior faces, first order (the cells' states), at
        // rest (grid speed 0): ns per face.
        std::vector<Vec3> normals(mesh.interior_face_count);
        for (Index f = 0; f < mesh.interior_face_count; ++f)
            normals[f] = mesh.face_area_vector[f] * (1.0 / norm(mesh.face_area_vector[f]));
        const GasModel gas;
        for (const char* name : {"ausm_plus", "roe"}) {
            const NumericalFlux flux = numerical_flux(name);
            double sum = 0.0;
            const double flux_s = best_seconds(repeats, [&] {
                sum = 0.0;
                for (Index f = 0; f < mesh.interior_face_count; ++f) {
                    const double* a = &q[std::size_t(mesh.face_owner[f]) * 5];
                    const double* b = &q[std::size_t(mesh.face_neighbour[f]) * 5];
                    const FlowVector F = flux({a[0], {a[1], a[2], a[3]}, a[4]},
                                              {b[0], {b[1], b[2], b[3]}, b[4]}, normals[f], 0.0,
                                              gas);
                    sum += F[0] + F[1] + F[2] + F[3] + F[4];
                }
            });
            std::printf("  %-9s flux over faces    %8.3f ms  %6.2f ns/face    checksum %.17g\n",
                        name, 1e3 * flux_s, 1e9 * flux_s / double(mesh.interior_face_count), sum);
        }
        std::printf("  peak memory %.0f MB\n", bench::peak_rss_mb());
    } catch (const std::exception& error) {
        std::fprintf(stderr, "bench_kernels: %s\n", error.what());
        return 1;
    }
    return 0;
}
