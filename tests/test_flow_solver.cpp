// The ALE Euler solver on 1 or 2 ranks: freestream preservation on a moving, deforming
// mesh (geometric conservation law), the supersonic wedge against the exact oblique
// shock, the Sod shock tube with dual time stepping against the exact Riemann solution,
// and 1-rank versus 2-rank results.
#include "core/constants.hpp"
#include "flow/cfl_control.hpp"
#include "flow/flow_solver.hpp"
#include "flow/step_start.hpp"
#include "flow_test_support.hpp"
#include "io/hdf5_file.hpp"
#include "motion/rigid_motion.hpp"
#include "mpi_test_support.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>

using namespace spinflex;
using spinflex::test::output_dir;
using spinflex::test::world;

namespace {

Primitive freestream_of(double mach, double pressure, double temperature, double alpha, double beta,
                        const GasModel& gas) {
    const double density = pressure / (gas.gas_constant_J_per_kgK * temperature);
    const double speed = mach * std::sqrt(gas.gamma * pressure / density);
    return {density,
            {speed * std::cos(alpha) * std::cos(beta), -speed * std::sin(beta),
             speed * std::sin(alpha) * std::cos(beta)},
            pressure};
}

// Values of the owned cells in global order, from every rank (on rank 0).
std::vector<double> gather_global(const DistributedMesh& distributed,
                                  const std::vector<double>& values, int components) {
    const Mesh& mesh = distributed.mesh;
    std::vector<double> mine;
    for (Index c = 0; c < mesh.owned_cell_count; ++c) {
        mine.push_back(double(mesh.cell_global_ids[c]));
        for (int k = 0; k < components; ++k)
            mine.push_back(values[std::size_t(c) * components + k]);
    }
    const auto all = world().all_gather(mine);
    std::vector<double> result(std::size_t(distributed.global_cell_count) * components);
    for (std::size_t p = 0; p < all.size(); p += components + 1)
        for (int k = 0; k < components; ++k)
            result[std::size_t(all[p]) * components + k] = all[p + 1 + k];
    return result;
}

// Writes this run's values (rank 0) and, on 2 ranks, returns the 1-rank run's ones.
std::vector<double> compare_with_serial(const std::string& name,
                                        const std::vector<double>& global) {
    const std::string path =
        output_dir() + "/" + name + "_" + std::to_string(world().size()) + ".h5";
    if (world().is_root()) Hdf5File(path, Hdf5Mode::create).write<double>("/values", global);
    if (world().size() == 1 || !world().is_root()) return {};
    const std::string serial = output_dir() + "/" + name + "_1.h5";
    if (!std::filesystem::exists(serial)) {
        ADD_FAILURE() << "run the 1-rank test first (" << serial << ")";
        return {};
    }
    return Hdf5File(serial, Hdf5Mode::read).read<double>("/values");
}

double l1_relative_difference(const std::vector<double>& a, const std::vector<double>& b) {
    double difference = 0.0, size = 0.0;
    for (std::size_t i = 0; i < a.size() && i < b.size(); ++i)
        difference += std::abs(a[i] - b[i]), size += std::abs(b[i]);
    return difference / size;
}

double max_relative_difference(const std::vector<double>& a, const std::vector<double>& b) {
    double worst = 0.0, scale = 0.0;
    for (double v : b)
        scale = std::max(scale, std::abs(v));
    for (std::size_t i = 0; i < a.size() && i < b.size(); ++i)
        worst = std::max(worst, std::abs(a[i] - b[i]));
    return worst / scale;
}

// On 2 ranks: the state gathered in global order equals the 1-rank run's (written by it
// under `name`) to `tolerance` of its largest value.
void expect_same_as_serial(const std::string& name, const DistributedMesh& distributed,
                           const std::vector<double>& state, double tolerance) {
    const auto global = gather_global(distributed, state, 5);
    const auto serial = compare_with_serial(name, global);
    if (!serial.empty()) {
        EXPECT_LT(max_relative_difference(global, serial), tolerance) << name;
    }
}

// The largest difference of two states of the owned cells, per variable over the free
// stream's density, momentum rho |V| and total energy (all ranks).
double largest_scaled_difference(const DistributedMesh& distributed, const FlowSettings& settings,
                                 const std::vector<double>& a, const std::vector<double>& b) {
    const Primitive& q = settings.freestream;
    const double speed = norm(q.velocity);
    const double energy = q.pressure / (settings.gas.gamma - 1.0) + 0.5 * q.density * speed * speed;
    const double scales[5] = {q.density, q.density * speed, q.density * speed, q.density * speed,
                              energy};
    double largest = 0.0;
    for (Index e = 0; e < 5 * distributed.mesh.owned_cell_count; ++e)
        largest = std::max(largest, std::abs(a[e] - b[e]) / scales[e % 5]);
    return world().max(largest);
}

// The Sod tube of `cells` cells along x (1 m long, 0.02 m square section).
DistributedMesh sod_tube(int cells) {
    const std::string path = output_dir() + "/tube_" + std::to_string(cells) + ".su2";
    if (world().is_root()) test::write_box_su2(path, cells, 1, 1, 1.0, 0.02, 0.02);
    world().barrier();
    return distribute_mesh(world(), path);
}

FlowSettings sod_settings() {
    FlowSettings settings;
    settings.freestream = {1.0, {0.0, 0.0, 0.0}, 1.0};
    settings.flux = "roe";
    settings.boundaries = {{"xmin", BoundaryKind::supersonic_outflow},
                           {"xmax", BoundaryKind::supersonic_outflow},
                           {"sides", BoundaryKind::symmetry}};
    return settings;
}

// Sod's initial state: (1, 0, 1) left of x = 0.5, (0.125, 0, 0.1) right.
void start_sod(FlowSolver& solver) {
    const Mesh& mesh = solver.mesh();
    for (Index c = 0; c < mesh.cell_count(); ++c) {
        const bool left = mesh.cell_centroid[c].x < 0.5;
        const FlowVector u =
            conservative({left ? 1.0 : 0.125, {0, 0, 0}, left ? 1.0 : 0.1}, solver.settings().gas);
        for (int k = 0; k < 5; ++k)
            solver.state()[std::size_t(c) * 5 + k] = u[k];
    }
}

FlowSettings wedge_settings(const GasModel& gas) {
    FlowSettings settings;
    settings.freestream = freestream_of(2.5, 1e5, 300.0, 0.0, 0.0, gas);
    settings.flux = "roe";
    settings.order = 2;
    settings.boundaries = {{"wall", BoundaryKind::slip_wall},
                           {"inflow", BoundaryKind::supersonic_inflow},
                           {"top", BoundaryKind::farfield},
                           {"outflow", BoundaryKind::supersonic_outflow},
                           {"symmetry", BoundaryKind::symmetry}};
    return settings;
}

// Mean wall pressure on the ramp away from the corner (x >= 0.9), over p_inf: the
// post-shock plateau p2/p1.
double wedge_plateau_ratio(const FlowSolver& solver) {
    const Mesh& mesh = solver.mesh();
    std::vector<double> sums{0.0, 0.0};
    for (Index f = mesh.interior_face_count; f < mesh.face_count(); ++f) {
        if (mesh.marker_names[mesh.face_marker[f]] != "wall" || mesh.face_centroid[f].x < 0.9)
            continue;
        sums[0] +=
            primitive(&solver.state()[std::size_t(mesh.face_owner[f]) * 5], solver.settings().gas)
                .pressure;
        sums[1] += 1.0;
    }
    world().sum_in_place(sums);
    return sums[0] / sums[1] / solver.settings().freestream.pressure;
}

} // namespace

TEST(FlowSolver, FreestreamIsPreservedOnARotatingDeformingMesh) {
    DistributedMesh distributed = distribute_mesh(world(), test::mesh("freestream_box.msh"));
    GasModel gas;
    FlowSettings settings;
    settings.freestream = freestream_of(0.6, 5e4, 250.0, 0.3, 0.2, gas);
    settings.boundaries = {{"farfield", BoundaryKind::farfield}};
    for (const char* flux : {"roe", "ausm_plus"}) {
        settings.flux = flux;
        Mesh& mesh = distributed.mesh;
        const std::vector<Vec3> initial = mesh.nodes;
        FlowSolver solver(world(), distributed, settings);
        const FlowVector reference = conservative(settings.freestream, gas);
        const double dt = 0.01;
        for (int step = 1; step <= 50; ++step) {
            const double t = step * dt;
            // Rigid rotation about a tilted axis plus a smooth non-uniform deformation.
            const Eigen::Matrix3d R = body_to_inertial({0.8 * t, 0.5 * t, -0.3 * t});
            for (Index n = 0; n < mesh.node_count(); ++n) {
                const Vec3& x = initial[n];
                const double bump = 0.04 * std::sin(2 * constants::pi * t) *
                                    std::sin(constants::pi * x.x) * std::sin(constants::pi * x.y) *
                                    std::sin(constants::pi * x.z);
                const Eigen::Vector3d moved =
                    R * Eigen::Vector3d(x.x - 0.5 + bump, x.y - 0.5 - 0.5 * bump, x.z - 0.5);
                mesh.nodes[n] = {moved.x() + 0.5, moved.y() + 0.5, moved.z() + 0.5 + 0.1 * t};
            }
            solver.begin_physical_step(dt);
            for (int sub = 0; sub < 4; ++sub)
                solver.iterate(20.0);
            solver.end_physical_step();
        }
        double worst = 0.0;
        const double scales[5] = {reference[0], std::abs(reference[0]) * 300,
                                  std::abs(reference[0]) * 300, std::abs(reference[0]) * 300,
                                  reference[4]};
        for (Index c = 0; c < mesh.owned_cell_count; ++c)
            for (int k = 0; k < 5; ++k)
                worst = std::max(worst,
                                 std::abs(solver.state()[std::size_t(c) * 5 + k] - reference[k]) /
                                     scales[k]);
        worst = world().max(worst);
        if (world().is_root())
            std::printf("[ info ] %s: freestream after 50 BDF2 steps: max relative change %.2e\n",
                        flux, worst);
        EXPECT_LT(worst, 1e-12) << flux;
        mesh.nodes = initial;
        compute_geometry(mesh);
    }
}

// freeze_limiter_after_orders counts from the second-order start: a first-order phase that
// already passes the threshold must not freeze factors the limiter never computed (all 1:
// an unlimited second-order run).
TEST(FlowSolver, LimiterFreezesOnFactorsItComputed) {
    DistributedMesh distributed = distribute_mesh(world(), test::mesh("wedge.msh"));
    GasModel gas;
    FlowSettings settings = wedge_settings(gas);
    settings.first_order_iterations = 200;
    settings.freeze_limiter_after_orders = 1.0;
    FlowSolver solver(world(), distributed, settings);
    double first_order_drop = 0.0;
    int iteration = 0;
    for (; iteration < settings.first_order_iterations; ++iteration)
        first_order_drop =
            -std::log10(solver.iterate(std::min(50.0, 2.0 + 0.5 * iteration)).relative);
    ASSERT_GT(first_order_drop, 2.0) << "the first-order phase must pass the threshold here";
    EXPECT_FALSE(solver.limiter_frozen());
    solver.iterate(50.0); // the first second-order iteration: the reference, not frozen yet
    EXPECT_FALSE(solver.limiter_frozen());
    for (++iteration; iteration < 1000 && !solver.limiter_frozen(); ++iteration)
        solver.iterate(50.0);
    ASSERT_TRUE(solver.limiter_frozen());
    double smallest = 1.0;
    for (double factor : solver.limiter_factors())
        smallest = std::min(smallest, factor);
    smallest = -world().max(-smallest);
    EXPECT_LT(smallest, 0.9) << "the frozen factors are the limiter's (the shock limits some)";
}

// A limiter frozen early (1 order) makes the converged state another discrete problem's;
// refreezing it at each converged state (relaxation 0.5) until no factor moves by 1e-6
// must lead back to the live limiter's solution (the wedge converges with it live).
TEST(FlowSolver, RefreezingTheLimiterConvergesToTheLiveLimitersSolution) {
    DistributedMesh distributed = distribute_mesh(world(), test::mesh("wedge.msh"));
    GasModel gas;
    FlowSettings settings = wedge_settings(gas);
    auto difference = [&](const std::vector<double>& a, const std::vector<double>& b) {
        return largest_scaled_difference(distributed, settings, a, b);
    };
    const double stop = 1e-10;
    auto converge = [&](FlowSolver& solver, int& iterations) {
        for (int k = 0; k < 5000; ++k, ++iterations)
            if (solver.iterate(std::min(50.0, 2.0 + 0.5 * iterations), stop).converged) return true;
        return false;
    };
    int live_iterations = 0;
    FlowSolver live(world(), distributed, settings);
    ASSERT_TRUE(converge(live, live_iterations));
    ASSERT_FALSE(live.limiter_frozen());

    settings.freeze_limiter_after_orders = 1.0;
    FlowSolver frozen(world(), distributed, settings);
    int iterations = 0;
    ASSERT_TRUE(converge(frozen, iterations));
    ASSERT_TRUE(frozen.limiter_frozen());
    const double once = difference(frozen.state(), live.state());
    int checks = 1;
    double change = frozen.refreeze_limiter(0.5, 1e-6);
    const double first_change = change;
    for (; change >= 1e-6 && checks < 60; ++checks) {
        ASSERT_TRUE(converge(frozen, iterations));
        change = frozen.refreeze_limiter(0.5, 1e-6);
    }
    const double refrozen = difference(frozen.state(), live.state());
    if (world().is_root())
        std::printf("[ info ] wedge: live limiter %d iterations; frozen at 1 order: states %.2e "
                    "from the live solution, limiter change %.2e; after %d limiter checks "
                    "(%d iterations in all): %.2e (last change %.1e)\n",
                    live_iterations, once, first_change, checks, iterations, refrozen, change);
    EXPECT_GT(once, 1e-4)
        << "freezing at 1 order must change the problem for this test to show anything";
    EXPECT_LT(change, 1e-6);
    // The states follow the limiter by about once / first_change = 0.04 per unit change: a
    // last change below 1e-6 leaves them within about 4e-8 of the live solution.
    EXPECT_LT(refrozen, 1e-6);
    // So the partition no longer matters (frozen once, 1 and 2 ranks were 6.3e-3 and
    // 6.8e-3 from the live solution).
    expect_same_as_serial("wedge_refrozen", distributed, frozen.state(), 1e-6);
}

TEST(FlowSolver, WangsVenkatakrishnanLimiterConvergesTheWedgeToTheObliqueShock) {
    // epsilon = 0.05 (range of each variable over the domain): live (never frozen), the
    // residual falls 10 orders and the ramp's post-shock plateau is the exact one to 1 %;
    // the domain's range is an all-reduced min/max, so 1 and 2 ranks agree to round-off
    // (the residual's sums) - checked against the serial run's state.
    DistributedMesh distributed = distribute_mesh(world(), test::mesh("wedge.msh"));
    GasModel gas;
    FlowSettings settings = wedge_settings(gas);
    settings.limiter = Limiter::venkatakrishnan_wang;
    settings.venkatakrishnan_k = 0.05;
    FlowSolver solver(world(), distributed, settings);
    ResidualReport report;
    int iterations = 0;
    for (; iterations < 3000 && report.relative >= 1e-10; ++iterations)
        report = solver.iterate(std::min(50.0, 2.0 + 0.5 * iterations));
    const double ratio = wedge_plateau_ratio(solver);
    if (world().is_root())
        std::printf("[ info ] wedge, Venkatakrishnan-Wang: %.1f orders in %d LU-SGS iterations, "
                    "plateau p2/p1 = %.4f (exact 1.8639)\n",
                    -std::log10(report.relative), iterations, ratio);
    EXPECT_LT(report.relative, 1e-10);
    EXPECT_FALSE(solver.limiter_frozen());
    EXPECT_NEAR(ratio, 1.8639, 0.01 * 1.8639);
    expect_same_as_serial("wedge_wang", distributed, solver.state(), 1e-8);
}

TEST(FlowSolver, SupersonicWedgeMatchesTheExactObliqueShock) {
    DistributedMesh distributed = distribute_mesh(world(), test::mesh("wedge.msh"));
    GasModel gas;
    const FlowSettings settings = wedge_settings(gas);
    FlowSolver solver(world(), distributed, settings);
    ResidualReport report;
    int iterations = 0;
    for (; iterations < 3000; ++iterations) {
        const double cfl = std::min(50.0, 2.0 + 0.5 * iterations);
        report = solver.iterate(cfl);
        if (report.relative < 1e-8) break;
    }
    if (world().is_root())
        std::printf("[ info ] wedge: residual fell %.1f orders in %d LU-SGS iterations\n",
                    -std::log10(report.relative), iterations);
    EXPECT_LT(report.relative, 1e-8);
    const double ratio = wedge_plateau_ratio(solver);
    if (world().is_root())
        std::printf("[ info ] wedge: plateau p2/p1 = %.4f (exact 1.8639)\n", ratio);
    EXPECT_NEAR(ratio, 1.8639, 0.01 * 1.8639);
    const Mesh& mesh = distributed.mesh;
    // Shock angle: where the pressure crosses (p1 + p2) / 2 between cells near y = 0.6.
    std::vector<double> crossing{0.0, 0.0};
    const double middle = 0.5 * (1.0 + 1.8639) * settings.freestream.pressure;
    for (Index f = 0; f < mesh.interior_face_count; ++f) {
        const Index a = mesh.face_owner[f], b = mesh.face_neighbour[f];
        const Vec3 &xa = mesh.cell_centroid[a], &xb = mesh.cell_centroid[b];
        if (std::abs(xa.y - 0.6) > 0.05 || std::abs(xb.y - 0.6) > 0.05 ||
            a >= mesh.owned_cell_count)
            continue;
        const double pa = primitive(&solver.state()[std::size_t(a) * 5], gas).pressure;
        const double pb = primitive(&solver.state()[std::size_t(b) * 5], gas).pressure;
        if ((pa - middle) * (pb - middle) >= 0.0) continue;
        const double t = (middle - pa) / (pb - pa);
        const Vec3 x = xa + (xb - xa) * t;
        crossing[0] += std::atan2(x.y, x.x - 0.5) * 180.0 / constants::pi;
        crossing[1] += 1.0;
    }
    world().sum_in_place(crossing);
    ASSERT_GT(crossing[1], 0.0);
    const double angle = crossing[0] / crossing[1];
    if (world().is_root())
        std::printf("[ info ] wedge: shock angle %.2f deg (exact 31.85)\n", angle);
    EXPECT_NEAR(angle, 31.85, 1.0);
    // The converged state on 2 ranks equals the 1-rank one to the convergence level.
    expect_same_as_serial("wedge", distributed, solver.state(), 1e-8);
}

TEST(FlowSolver, ExplicitStepsAreTheSameOnOneAndTwoRanks) {
    // First order on the missile, second order (gradients, limiter, ghost geometry) on
    // the wedge: only the order of the face sums differs, so the results agree to round-off.
    struct Case {
        const char* mesh;
        int order;
        const char* name;
    };
    for (const Case& run : {Case{"missile_coarse.msh", 1, "explicit_missile"},
                            Case{"wedge.msh", 2, "explicit_wedge"}}) {
        DistributedMesh distributed = distribute_mesh(world(), test::mesh(run.mesh));
        GasModel gas;
        FlowSettings settings;
        settings.freestream =
            freestream_of(2.5, 35600.0, 236.15, 2.07 * constants::pi / 180, 0.0, gas);
        settings.flux = "ausm_plus";
        settings.order = run.order;
        settings.boundaries = {{"wall", BoundaryKind::slip_wall}};
        if (run.order == 1)
            settings.boundaries.push_back({"farfield", BoundaryKind::farfield});
        else
            settings.boundaries.insert(settings.boundaries.end(),
                                       {{"inflow", BoundaryKind::supersonic_inflow},
                                        {"outflow", BoundaryKind::supersonic_outflow},
                                        {"top", BoundaryKind::farfield},
                                        {"symmetry", BoundaryKind::symmetry}});
        FlowSolver solver(world(), distributed, settings);
        for (int i = 0; i < 20; ++i)
            solver.explicit_step(0.5);
        const auto global = gather_global(distributed, solver.state(), 5);
        const auto serial = compare_with_serial(run.name, global);
        if (!serial.empty()) {
            EXPECT_LT(max_relative_difference(global, serial), 1e-13) << run.mesh;
        }
    }
}

namespace {

// The Sod tube of `cells` cells with dual time to t = 0.2 (dt = 0.2 / cells, physical CFL
// about 0.37 at the shock; LU-SGS at CFL 10 to a relative drop of 1e-4 per step, 40
// sub-iterations at most), the limiter relaxed between steps by `relaxation`: its L1
// density error against the exact solution, per unit cross-section (x in [0, 1]); the most
// sub-iterations a step took and the global state, if asked.
double sod_l1_error(int cells, double relaxation, std::vector<double>* global = nullptr,
                    int* most = nullptr) {
    const test::ExactRiemann exact({1.0, 0.0, 1.0}, {0.125, 0.0, 0.1}, 1.4);
    DistributedMesh distributed = sod_tube(cells);
    FlowSettings settings = sod_settings();
    settings.limiter_step_relaxation = relaxation;
    FlowSolver solver(world(), distributed, settings);
    start_sod(solver);
    const Mesh& mesh = distributed.mesh;
    int most_subiterations = 0;
    for (int step = 0; step < cells; ++step) {
        solver.begin_physical_step(0.2 / cells);
        int sub = 0;
        for (; sub < 40; ++sub)
            if (solver.iterate(10.0).relative < 1e-4) break;
        most_subiterations = std::max(most_subiterations, sub + 1);
        solver.end_physical_step();
    }
    double error = 0.0;
    for (Index c = 0; c < mesh.owned_cell_count; ++c) {
        const double rho = solver.state()[std::size_t(c) * 5];
        error += std::abs(rho - exact.sample((mesh.cell_centroid[c].x - 0.5) / 0.2).density) *
                 mesh.cell_volume[c];
    }
    if (global) *global = gather_global(distributed, solver.state(), 5);
    if (most) *most = most_subiterations;
    return world().sum(error) / (0.02 * 0.02);
}

} // namespace

TEST(FlowSolver, SodShockTubeWithDualTimeConvergesToTheExactSolution) {
    const test::ExactRiemann exact({1.0, 0.0, 1.0}, {0.125, 0.0, 0.1}, 1.4);
    EXPECT_NEAR(exact.star_pressure(), 0.30313, 1e-5); // Toro, table 4.2
    std::vector<double> errors;
    for (int cells : {50, 100, 200}) {
        std::vector<double> global;
        int most = 0;
        const double error = sod_l1_error(cells, 1.0, &global, &most);
        if (world().is_root())
            std::printf("[ info ] Sod, %d cells: L1 density error %.4e, at most %d sub-iterations "
                        "per step\n",
                        cells, error, most);
        errors.push_back(error);
        if (cells == 100) {
            const auto serial = compare_with_serial("sod", global);
            // Unsteady runs agree to the sub-iteration convergence (relative drop 1e-4):
            // in L1 (pointwise, a shock shifted by a fraction of a cell differs by O(1)).
            if (!serial.empty()) {
                const double l1 = l1_relative_difference(global, serial);
                std::printf("[ info ] Sod, 100 cells: 2 ranks vs 1 rank: L1 %.2e, max %.2e\n", l1,
                            max_relative_difference(global, serial));
                EXPECT_LT(l1, 1e-5);
                EXPECT_LT(max_relative_difference(global, serial), 1e-4);
            }
        }
    }
    // A second-order scheme with a limiter gives about 5e-3 at 100 cells (Toro, ch. 13-14);
    // the error of a solution with discontinuities falls at least with h^(1/2).
    EXPECT_LT(errors[1], 8e-3);
    EXPECT_LT(errors[1], errors[0] / std::sqrt(2.0));
    EXPECT_LT(errors[2], errors[1] / std::sqrt(2.0));
}

namespace {

// How sod_with solves (the defaults: scalar preconditioner rebuilt every Newton step,
// from U^n, matrix-free); the outputs, if given, receive the mean start residual over that
// of U^n and the block Jacobian builds.
struct SodOptions {
    std::string preconditioner = "scalar";
    bool extrapolate_start = false;
    bool preconditioner_per_step = false;
    int refresh_steps = 1;
    bool first_order_operator = false;
    bool ilu_streamwise = false, face_states = false;
    bool quadratic_start = false;    // with extrapolate_start
    double limiter_relaxation = 1.0; // limiter_step_relaxation
    double* start_relative = nullptr;
    long long* jacobian_builds = nullptr;
};

// The Sod tube of `cells` cells integrated with dual time to t = 0.2 with the given
// pseudo-time solver, each step converged `orders` orders; returns the global state.
std::vector<double> sod_with(PseudoTimeSolver pseudo, int cells, double orders, int& most,
                             const SodOptions& options = {}) {
    DistributedMesh distributed = sod_tube(cells);
    FlowSettings settings = sod_settings();
    settings.krylov_first_order_jacobian = options.first_order_operator;
    settings.extrapolate_start = options.extrapolate_start;
    settings.quadratic_extrapolation = options.quadratic_start;
    settings.limiter_step_relaxation = options.limiter_relaxation;
    settings.preconditioner_per_physical_step = options.preconditioner_per_step;
    settings.preconditioner_refresh_steps = options.refresh_steps;
    settings.ilu_streamwise = options.ilu_streamwise;
    settings.preconditioner_face_states = options.face_states;
    settings.pseudo_time_solver = pseudo;
    settings.krylov_iterations = 20;
    settings.krylov_tolerance = 1e-3;
    settings.preconditioner = options.preconditioner;
    FlowSolver solver(world(), distributed, settings);
    start_sod(solver);
    const double dt = 0.2 / cells;
    most = 0;
    for (int step = 0; step < cells; ++step) {
        solver.begin_physical_step(dt);
        int sub = 0;
        double relative = 1.0;
        while (sub < 400 && (relative = solver.iterate(1e3, std::pow(10.0, -orders)).relative) >=
                                std::pow(10.0, -orders)) {
            if (sub == 0 && options.start_relative) *options.start_relative += relative / cells;
            ++sub;
        }
        most = std::max(most, sub);
        solver.end_physical_step();
    }
    if (options.jacobian_builds) *options.jacobian_builds = solver.block_jacobian_builds();
    return gather_global(distributed, solver.state(), 5);
}

// The Sod tube of 60 cells, 8 orders per step, 30 steps whose pseudo-time CFL falls from
// 1000 to 1 at step 15, block ILU factors kept per physical step and for `refresh_steps`
// steps.
std::vector<double> sod_cfl_change(int refresh_steps, long long& builds, int& most) {
    DistributedMesh distributed = sod_tube(60);
    FlowSettings settings = sod_settings();
    settings.pseudo_time_solver = PseudoTimeSolver::newton_krylov;
    settings.krylov_iterations = 20;
    settings.krylov_tolerance = 1e-3;
    settings.preconditioner = "block_ilu";
    settings.preconditioner_per_physical_step = true;
    settings.preconditioner_refresh_steps = refresh_steps;
    FlowSolver solver(world(), distributed, settings);
    start_sod(solver);
    most = 0;
    for (int step = 0; step < 30; ++step) {
        solver.begin_physical_step(0.2 / 60);
        const double cfl = step < 15 ? 1e3 : 1.0;
        int sub = 0;
        while (sub < 400 && solver.iterate(cfl, 1e-8).relative >= 1e-8)
            ++sub;
        most = std::max(most, sub);
        solver.end_physical_step();
    }
    builds = solver.block_jacobian_builds();
    return gather_global(distributed, solver.state(), 5);
}

// The largest relative difference of two Sod runs, printed with what they were.
double reported_difference(const std::vector<double>& a, const std::vector<double>& b,
                           const std::string& what) {
    const double difference = max_relative_difference(a, b);
    if (world().is_root())
        std::printf("[ info ] Sod, 60 cells, 8 orders per step: %s; states differ by %.2e\n",
                    what.c_str(), difference);
    return difference;
}

} // namespace

TEST(FlowSolver, AnExtrapolatedStartSolvesTheSameUnsteadyEquationsFromCloser) {
    // Starting each step from 2 U^n - U^(n-1) changes the path, not the equations: the
    // limiter stays that of U^n (evaluated with the reference residual). Evaluated at the
    // extrapolated state instead, the two runs differ by the limiter's change (1e-3 in the
    // missile's Q), far above the 1e-6 that 8 orders per step leave here.
    // The start's residual, relative to that of U^n, is 1 from U^n by definition and below
    // it from the extrapolation (averaged over the steps).
    int most_plain = 0, most_extrapolated = 0;
    double plain_start = 0.0, extrapolated_start = 0.0;
    const auto plain = sod_with(PseudoTimeSolver::newton_krylov, 60, 8.0, most_plain,
                                {.preconditioner = "block_ilu", .start_relative = &plain_start});
    const auto extrapolated = sod_with(PseudoTimeSolver::newton_krylov, 60, 8.0, most_extrapolated,
                                       {.preconditioner = "block_ilu",
                                        .extrapolate_start = true,
                                        .start_relative = &extrapolated_start});
    char what[96];
    std::snprintf(what, sizeof what, "start residual / that of U^n %.3f (extrapolated) vs %.3f",
                  extrapolated_start, plain_start);
    EXPECT_LT(reported_difference(extrapolated, plain, what), 1e-6);
    EXPECT_NEAR(plain_start, 1.0, 1e-12);
    EXPECT_LT(extrapolated_start, 0.7);
}

TEST(FlowSolver, AQuadraticStartSolvesTheSameUnsteadyEquations) {
    // 3 U^n - 3 U^(n-1) + U^(n-2) from the third step on (the linear one before): the
    // path changes, not the equations (the limiter stays that of U^n).
    int most_linear = 0, most_quadratic = 0;
    double linear_start = 0.0, quadratic_start = 0.0;
    const auto linear = sod_with(PseudoTimeSolver::newton_krylov, 60, 8.0, most_linear,
                                 {.preconditioner = "block_ilu",
                                  .extrapolate_start = true,
                                  .start_relative = &linear_start});
    const auto quadratic = sod_with(PseudoTimeSolver::newton_krylov, 60, 8.0, most_quadratic,
                                    {.preconditioner = "block_ilu",
                                     .extrapolate_start = true,
                                     .quadratic_start = true,
                                     .start_relative = &quadratic_start});
    char what[112];
    std::snprintf(what, sizeof what,
                  "start residual / that of U^n %.3f (quadratic) vs %.3f (linear)", quadratic_start,
                  linear_start);
    EXPECT_LT(reported_difference(quadratic, linear, what), 1e-6);
    EXPECT_LT(quadratic_start, linear_start); // (0.098 against 0.202 when written)
}

TEST(FlowSolver, ALimiterRelaxedBetweenStepsFollowsItsRule) {
    // Two runs in step: the first step takes the live limiter in both (no earlier factors),
    // so both reach the same U^1; in the second the relaxed run's factors must be
    // min(live, previous + 1/2 (live - previous)) of the live run's, to the last bit.
    DistributedMesh distributed = sod_tube(60);
    FlowSettings settings = sod_settings();
    FlowSolver live(world(), distributed, settings);
    settings.limiter_step_relaxation = 0.5;
    FlowSolver relaxed(world(), distributed, settings);
    start_sod(live);
    start_sod(relaxed);
    std::vector<double> previous;
    for (int step = 0; step < 2; ++step) {
        for (FlowSolver* solver : {&live, &relaxed}) {
            solver->begin_physical_step(0.2 / 60);
            for (int sub = 0; sub < 40; ++sub)
                if (solver->iterate(10.0).relative < 1e-6) break;
        }
        const std::vector<double>& a = live.limiter_factors();
        const std::vector<double>& b = relaxed.limiter_factors();
        ASSERT_EQ(a.size(), b.size());
        double largest = 0.0;
        int moved = 0;
        for (std::size_t k = 0; k < a.size(); ++k) {
            const double expected =
                step == 0 ? a[k] : relaxed_limiter_factor(previous[k], a[k], 0.5);
            largest = std::max(largest, std::abs(b[k] - expected));
            moved += expected != a[k];
        }
        EXPECT_EQ(world().max(largest), 0.0) << "step " << step + 1;
        const double moved_anywhere = world().sum(double(moved));
        if (step == 1) {
            EXPECT_GT(moved_anywhere, 0.0) << "the shock moved some factor up";
        }
        previous = b;
        for (FlowSolver* solver : {&live, &relaxed})
            solver->end_physical_step();
    }
}

TEST(FlowSolver, ALimiterRelaxedBetweenStepsKeepsTheSodSolution) {
    // The relaxed limiter rises by half the live one's rise per step and falls with it at
    // once: about as accurate as the live one against the exact solution (which the live one
    // meets at 5e-3 here, SodShockTubeWithDualTimeConvergesToTheExactSolution), and the
    // same on one and two ranks.
    std::vector<double> global;
    const double live = sod_l1_error(100, 1.0);
    const double relaxed = sod_l1_error(100, 0.5, &global);
    if (world().is_root())
        std::printf("[ info ] Sod, 100 cells: L1 density error %.4e (limiter relaxed by 1/2 "
                    "between steps) against %.4e (live)\n",
                    relaxed, live);
    EXPECT_LT(relaxed, 1.1 * live);
    EXPECT_LT(relaxed, 8e-3);
    const auto serial = compare_with_serial("sod_relaxed_limiter", global);
    if (!serial.empty()) {
        EXPECT_LT(l1_relative_difference(global, serial), 1e-5);
        EXPECT_LT(max_relative_difference(global, serial), 1e-4);
    }
}

TEST(FlowSolver, NewtonKrylovAndLuSgsSolveTheSameUnsteadyEquations) {
    // With the limiter frozen within each step both pseudo-time solvers converge to the
    // same discrete BDF2 solution: converged 8 orders per step, the two differ by the
    // remaining sub-iteration error (relative 1e-8 of the step's first residual, which
    // accumulates over 60 steps to well below 1e-6).
    int most_lusgs = 0, most_newton = 0;
    const auto lusgs = sod_with(PseudoTimeSolver::lu_sgs, 60, 8.0, most_lusgs);
    const auto newton = sod_with(PseudoTimeSolver::newton_krylov, 60, 8.0, most_newton);
    const std::string what = "LU-SGS at most " + std::to_string(most_lusgs) +
                             " iterations, Newton-Krylov at most " + std::to_string(most_newton) +
                             " Newton steps";
    EXPECT_LT(reported_difference(newton, lusgs, what), 1e-6);
    EXPECT_LT(most_newton, most_lusgs);
    // The block ILU preconditioner (exact first-order Roe Jacobian) changes the path only.
    int most_block = 0;
    const auto block = sod_with(PseudoTimeSolver::newton_krylov, 60, 8.0, most_block,
                                {.preconditioner = "block_ilu"});
    if (world().is_root())
        std::printf("[ info ] Sod, block preconditioner: at most %d Newton steps; differs by "
                    "%.2e\n",
                    most_block, max_relative_difference(block, lusgs));
    EXPECT_LT(max_relative_difference(block, lusgs), 1e-6);
    EXPECT_LT(most_block, most_lusgs);
    // 1 rank vs 2 ranks: the same equations, solved to 8 orders on either.
    const auto serial = compare_with_serial("sod_newton", newton);
    if (!serial.empty()) {
        EXPECT_LT(max_relative_difference(newton, serial), 1e-6);
    }
}

TEST(FlowSolver, TheFirstOrderJacobianOperatorSolvesTheSameUnsteadyEquations) {
    // krylov_operator first_order: GMRES on the assembled first-order Jacobian (a defect
    // correction of the second-order residual) converges to the same BDF2 solution as
    // LU-SGS, 8 orders per step, to the remaining sub-iteration error.
    int most_lusgs = 0, most_defect = 0;
    const auto lusgs = sod_with(PseudoTimeSolver::lu_sgs, 60, 8.0, most_lusgs);
    const auto defect = sod_with(PseudoTimeSolver::newton_krylov, 60, 8.0, most_defect,
                                 {.preconditioner = "block_ilu", .first_order_operator = true});
    const std::string what = "LU-SGS at most " + std::to_string(most_lusgs) +
                             " iterations, first-order operator at most " +
                             std::to_string(most_defect);
    EXPECT_LT(reported_difference(defect, lusgs, what), 1e-6);
    // The assembled blocks are the first-order residual's Jacobian: with them the defect
    // correction converges in fewer iterations than LU-SGS's approximate one (9 vs 21).
    EXPECT_LT(most_defect, most_lusgs);
}

namespace {
// The Sod tube (60 cells, 8 orders per step) with block ILU factors built at every Newton
// step against factors kept for the physical step and for `refresh_steps` of them: the
// largest difference of the states (printed with the builds and Newton steps of each).
double kept_against_fresh(int refresh_steps, long long& builds_fresh, long long& builds_kept) {
    int most_fresh = 0, most_kept = 0;
    const auto fresh = sod_with(PseudoTimeSolver::newton_krylov, 60, 8.0, most_fresh,
                                {.preconditioner = "block_ilu", .jacobian_builds = &builds_fresh});
    const auto kept = sod_with(PseudoTimeSolver::newton_krylov, 60, 8.0, most_kept,
                               {.preconditioner = "block_ilu",
                                .preconditioner_per_step = true,
                                .refresh_steps = refresh_steps,
                                .jacobian_builds = &builds_kept});
    const std::string what = "factors rebuilt every Newton step (" + std::to_string(builds_fresh) +
                             " builds, at most " + std::to_string(most_fresh) +
                             " Newton steps) vs kept for " + std::to_string(refresh_steps) +
                             " physical step(s) (" + std::to_string(builds_kept) + ", at most " +
                             std::to_string(most_kept) + ")";
    return reported_difference(kept, fresh, what);
}
} // namespace

TEST(FlowSolver, ABlockPreconditionerKeptForThePhysicalStepChangesThePathOnly) {
    // Built at the first Newton step of each physical step and kept for its later ones,
    // the block ILU factors only precondition: the Newton residual is the current state's,
    // so 8 orders per step give the same BDF2 solution as factors rebuilt at every Newton
    // step (to the 1e-6 the sub-iteration error accumulates to, as above), with one build
    // per physical step instead of one per Newton step.
    long long builds_fresh = 0, builds_kept = 0;
    EXPECT_LT(kept_against_fresh(1, builds_fresh, builds_kept), 1e-6);
    EXPECT_EQ(builds_kept, 60);
    EXPECT_GT(builds_fresh, 2 * builds_kept); // more than two Newton steps per step
}

TEST(FlowSolver, ABlockPreconditionerKeptAcrossPhysicalStepsChangesThePathOnly) {
    // Kept for 10 physical steps (built at steps 0, 1 - the first BDF2 step - and 10, 20,
    // .., 50 of the 60), the factors still only precondition: the same BDF2 solution as
    // with factors built at every Newton step, to the 1e-6 of the tests above.
    long long builds_fresh = 0, builds_kept = 0;
    EXPECT_LT(kept_against_fresh(10, builds_fresh, builds_kept), 1e-6);
    EXPECT_EQ(builds_kept, 7);
    // Factors of an earlier step are rebuilt once a Newton step with them gains less than
    // half an order. Forced here: from step 15 on a pseudo-time CFL of 1 lets no Newton step
    // gain more than about 0.3 orders, so each of steps 15-29 rebuilds once (at its second
    // Newton step: then its factors are its own), and the solution stays the same.
    int most_adaptive = 0, most_fresh_jump = 0;
    long long builds_adaptive = 0, builds_fresh_jump = 0;
    const auto adaptive = sod_cfl_change(1000, builds_adaptive, most_adaptive);
    const auto fresh_jump = sod_cfl_change(1, builds_fresh_jump, most_fresh_jump);
    const std::string jump_what =
        "CFL 1000 -> 1 at step 15, factors kept for the run (" + std::to_string(builds_adaptive) +
        " builds, at most " + std::to_string(most_adaptive) + " Newton steps) vs every step (" +
        std::to_string(builds_fresh_jump) + ", at most " + std::to_string(most_fresh_jump) + ")";
    EXPECT_LT(reported_difference(adaptive, fresh_jump, jump_what), 1e-6);
    EXPECT_GT(builds_adaptive, 2);  // rebuilt after the change
    EXPECT_LE(builds_adaptive, 17); // at most once per step, and only after it
}

TEST(FlowSolver, AStreamwiseBlockIluAtFaceStatesChangesThePathOnly) {
    // ilu_ordering streamwise and preconditioner_states faces change the preconditioner
    // only: the same BDF2 solution as LU-SGS, 8 orders per step. The tube's cells are
    // numbered downstream first (reverse Cuthill-McKee from the upstream end), so the
    // streamwise sequence (+x here: the fluid is at rest) is a true permutation of them.
    int most_lusgs = 0, most_streamwise = 0;
    const auto lusgs = sod_with(PseudoTimeSolver::lu_sgs, 60, 8.0, most_lusgs);
    const auto streamwise =
        sod_with(PseudoTimeSolver::newton_krylov, 60, 8.0, most_streamwise,
                 {.preconditioner = "block_ilu", .ilu_streamwise = true, .face_states = true});
    const std::string what = "LU-SGS at most " + std::to_string(most_lusgs) +
                             " iterations, streamwise block ILU at face states at most " +
                             std::to_string(most_streamwise) + " Newton steps";
    EXPECT_LT(reported_difference(streamwise, lusgs, what), 1e-6);
    EXPECT_LT(most_streamwise, most_lusgs);
}

namespace {
// Newton steps on the first-order residual with GMRES(1) on its assembled Jacobian,
// preconditioned by the block ILU: an exact Newton step if (and only if) the ILU solves
// exactly. Ten BDF2 steps on a square of 12 x 12 cells (one layer) from the free stream
// with a density bump, 6 orders each at a pseudo-time CFL of 1e12 (the blocks are floats:
// below about 1e-7 even an exact Newton step gains only an order); returns the most
// Newton steps a step took.
int exact_newton_steps(const FlowSettings& base, bool streamwise) {
    const std::string path = output_dir() + "/square_12.su2";
    if (world().is_root()) test::write_box_su2(path, 12, 12, 1, 1.0, 1.0, 1.0 / 12);
    world().barrier();
    DistributedMesh distributed = distribute_mesh(world(), path);
    FlowSettings settings = base;
    settings.order = 1;
    settings.pseudo_time_solver = PseudoTimeSolver::newton_krylov;
    settings.preconditioner = "block_ilu";
    settings.krylov_first_order_jacobian = true;
    settings.krylov_iterations = 1;
    settings.krylov_tolerance = 1e-12;
    settings.ilu_streamwise = streamwise;
    FlowSolver solver(world(), distributed, settings);
    const Mesh& mesh = solver.mesh();
    for (Index c = 0; c < mesh.cell_count(); ++c) {
        const Vec3& x = mesh.cell_centroid[c];
        Primitive q = settings.freestream;
        q.density *=
            1.0 + 0.3 * std::exp(-(std::pow(x.x - 0.3, 2) + std::pow(x.y - 0.7, 2)) / 0.02);
        const FlowVector u = conservative(q, settings.gas);
        std::copy(u.begin(), u.end(), &solver.state()[std::size_t(c) * 5]);
    }
    int most = 0;
    for (int step = 0; step < 10; ++step) {
        solver.begin_physical_step(0.01);
        int sub = 0;
        while (sub < 100 && solver.iterate(1e12, 1e-6).relative >= 1e-6)
            ++sub;
        most = std::max(most, sub);
        solver.end_physical_step();
    }
    return most;
}
} // namespace

TEST(FlowSolver, TheStreamwiseBlockIluIsExactForASupersonicFlow) {
    // At Mach 3 along (1, -1, 0) every interior face of the square's grid (normals +-x,
    // +-y: normal Mach 2.1) has an upwind flux of its upstream cell only, so the
    // first-order Jacobian is block lower triangular in any order that follows x - y -
    // the streamwise order - and block ILU(0) is then its exact LU: GMRES(1) solves each
    // Newton step exactly and Newton converges quadratically (6 orders in 2 Newton steps:
    // 1.6e-3, 1.4e-7). The partition's order (breadth-first from the least-x cell, the
    // corner (0, 0), reversed) runs along x + y instead, across the flow: there the ILU
    // drops fill and GMRES(1) solves approximately (about 1.5 orders per Newton step: 4-5).
    // The ILU is rank-local, so across two ranks it is not exact: one rank only.
    if (world().size() > 1) GTEST_SKIP() << "exact only within one rank's cells";
    GasModel gas;
    FlowSettings settings;
    const double speed = 3.0 * std::sqrt(gas.gamma) / std::sqrt(2.0); // Mach 3, rho = p = 1
    settings.freestream = {1.0, {speed, -speed, 0.0}, 1.0};
    settings.flux = "roe";
    settings.boundaries = {{"xmin", BoundaryKind::supersonic_inflow},
                           {"xmax", BoundaryKind::supersonic_outflow},
                           {"sides", BoundaryKind::farfield}};
    const int streamwise = exact_newton_steps(settings, true);
    const int partition = exact_newton_steps(settings, false);
    std::printf("[ info ] GMRES(1) on the block ILU, Mach 3 across a square: at most %d "
                "Newton steps per step in the streamwise order, %d in the partition's\n",
                streamwise, partition);
    EXPECT_LE(streamwise, 2);
    EXPECT_GE(partition, 2 * streamwise);
}

TEST(FlowSolver, NewtonKrylovConvergesTheWedgeWithEveryPreconditioner) {
    DistributedMesh distributed = distribute_mesh(world(), test::mesh("wedge.msh"));
    GasModel gas;
    for (const char* preconditioner : {"scalar", "block_sgs", "block_ilu"}) {
        FlowSettings settings = wedge_settings(gas);
        settings.pseudo_time_solver = PseudoTimeSolver::newton_krylov;
        settings.krylov_iterations = 20;
        settings.preconditioner = preconditioner;
        settings.freeze_limiter_after_orders = 3.0;
        FlowSolver solver(world(), distributed, settings);
        ResidualReport report;
        int steps = 0, evaluations = 0;
        for (; steps < 200; ++steps) {
            report = solver.iterate(std::min(1e4, 5.0 * std::pow(2.0, steps)), 1e-10);
            evaluations += report.residual_evaluations;
            if (report.relative < 1e-10) break;
        }
        const double ratio = wedge_plateau_ratio(solver);
        if (world().is_root())
            std::printf("[ info ] wedge, Newton-Krylov, %s preconditioner: %.1f orders in %d "
                        "Newton steps, %d residual evaluations; plateau p2/p1 = %.4f (exact "
                        "1.8639)\n",
                        preconditioner, -std::log10(report.relative), steps, evaluations, ratio);
        EXPECT_LT(report.relative, 1e-10) << preconditioner;
        EXPECT_NEAR(ratio, 1.8639, 0.01 * 1.8639) << preconditioner;
    }
}

TEST(FlowSolver, AnIterationReportsItsGmresSolve) {
    // The report's linear_iterations / linear_residual are GMRES's own: bounded by the
    // settings, the evaluations 1 + iterations of a matrix-free solve, and from one state
    // a longer solve ends at a smaller residual (GMRES minimises it over nested spaces).
    DistributedMesh distributed = distribute_mesh(world(), test::mesh("wedge.msh"));
    GasModel gas;
    auto iterate_once = [&](PseudoTimeSolver method, int iterations, double tolerance) {
        FlowSettings settings = wedge_settings(gas);
        settings.pseudo_time_solver = method;
        settings.krylov_iterations = iterations;
        settings.krylov_tolerance = tolerance;
        settings.preconditioner = "block_ilu";
        FlowSolver solver(world(), distributed, settings);
        for (int k = 0; k < 3; ++k) // away from the uniform start
            solver.iterate(5.0, 1e-10);
        return solver.iterate(50.0, 1e-10);
    };
    const ResidualReport lu_sgs = iterate_once(PseudoTimeSolver::lu_sgs, 20, 0.05);
    EXPECT_EQ(lu_sgs.linear_iterations, 0);
    EXPECT_EQ(lu_sgs.linear_residual, 0.0);
    const ResidualReport loose = iterate_once(PseudoTimeSolver::newton_krylov, 20, 0.05);
    EXPECT_GE(loose.linear_iterations, 1);
    EXPECT_LE(loose.linear_iterations, 20);
    EXPECT_EQ(loose.residual_evaluations, 1 + loose.linear_iterations);
    EXPECT_TRUE(loose.linear_residual <= 0.05 || loose.linear_iterations == 20);
    const ResidualReport one = iterate_once(PseudoTimeSolver::newton_krylov, 1, 1e-12);
    const ResidualReport six = iterate_once(PseudoTimeSolver::newton_krylov, 6, 1e-12);
    EXPECT_EQ(one.linear_iterations, 1);
    EXPECT_EQ(six.linear_iterations, 6);
    EXPECT_GT(one.linear_residual, 0.0);
    EXPECT_LT(six.linear_residual, one.linear_residual);
    EXPECT_LT(one.linear_residual, 1.0);
}

TEST(FlowSolver, LuSgsThenNewtonKrylovConvergesTheProblemLuSgsFreezesInFewerIterations) {
    // The hybrid runs LU-SGS up to the limiter's freeze, so both runs freeze the same
    // factors and then solve the same discrete problem: converged 10 orders, their states
    // differ by the remaining residual (relative 1e-10 of the first one) times the
    // problem's conditioning. Newton at the adaptive CFL must take far fewer iterations
    // after the freeze than LU-SGS at its ramp's CFL.
    DistributedMesh distributed = distribute_mesh(world(), test::mesh("wedge.msh"));
    GasModel gas;
    FlowSettings settings = wedge_settings(gas);
    settings.freeze_limiter_after_orders = 2.0;
    settings.krylov_iterations = 20;
    settings.preconditioner = "block_ilu";
    CflSettings cfl_settings;
    cfl_settings.start = 2.0;
    cfl_settings.ramp_end = 20.0;
    cfl_settings.ramp_iterations = 50;
    cfl_settings.maximum = 1e4;
    struct Run {
        std::vector<double> state;
        int iterations = 0, after_freeze = 0;
    };
    auto run = [&](PseudoTimeSolver solver_kind, bool adaptive) {
        settings.pseudo_time_solver = solver_kind;
        cfl_settings.adaptive = adaptive;
        FlowSolver solver(world(), distributed, settings);
        CflControl cfl(cfl_settings);
        Run result;
        for (; result.iterations < 3000; ++result.iterations) {
            const bool newton = solver.newton_krylov_now();
            const ResidualReport report =
                solver.iterate(cfl.current(result.iterations, newton), 1e-10);
            if (report.converged) break;
            cfl.observe(result.iterations, report.density_rms, report.second_order, newton);
            result.after_freeze += solver.limiter_frozen() ? 1 : 0;
        }
        result.state = solver.state();
        return result;
    };
    const Run lu_sgs = run(PseudoTimeSolver::lu_sgs, false);
    const Run hybrid = run(PseudoTimeSolver::lu_sgs_then_newton_krylov, true);
    ASSERT_LT(lu_sgs.iterations, 3000);
    ASSERT_LT(hybrid.iterations, 3000);
    const double difference =
        largest_scaled_difference(distributed, settings, lu_sgs.state, hybrid.state);
    if (world().is_root())
        std::printf("[ info ] wedge to 10 orders: LU-SGS %d iterations (%d after the freeze), "
                    "LU-SGS then Newton-Krylov %d (%d); states differ by %.2e\n",
                    lu_sgs.iterations, lu_sgs.after_freeze, hybrid.iterations, hybrid.after_freeze,
                    difference);
    EXPECT_LT(difference, 1e-7);
    EXPECT_LT(hybrid.after_freeze * 5, lu_sgs.after_freeze);
}

namespace {
// The wedge by LU-SGS until the limiter freezes 2 orders down, then Newton-Krylov on the
// assembled first-order Jacobian (a defect correction) with its block ILU kept for up to
// refresh_iterations Newton iterations, at a CFL number adapted up to 1000; stops after
// max_iterations or 10 orders. Every run freezes the same factors in the same LU-SGS
// iteration, so all solve the same discrete problem.
struct KeptJacobianRun {
    std::vector<double> state;
    int iterations = 0;
    long long builds = 0;
    bool converged = false;
};

FlowSettings kept_jacobian_settings(int refresh_iterations) {
    GasModel gas;
    FlowSettings settings = wedge_settings(gas);
    settings.freeze_limiter_after_orders = 2.0;
    settings.pseudo_time_solver = PseudoTimeSolver::lu_sgs_then_newton_krylov;
    settings.krylov_first_order_jacobian = true;
    settings.krylov_iterations = 20;
    settings.preconditioner = "block_ilu";
    settings.preconditioner_refresh_iterations = refresh_iterations;
    return settings;
}

CflSettings kept_jacobian_cfl() {
    return {.start = 2.0,
            .ramp_end = 20.0,
            .ramp_iterations = 50,
            .adaptive = true,
            .maximum = 1e3,
            .stall_iterations = 3};
}

KeptJacobianRun run_kept_jacobian(FlowSolver& solver, CflControl& cfl, int max_iterations) {
    KeptJacobianRun result;
    for (; result.iterations < max_iterations; ++result.iterations) {
        const bool newton = solver.newton_krylov_now();
        const ResidualReport report = solver.iterate(cfl.current(result.iterations, newton), 1e-10);
        if ((result.converged = report.converged)) break;
        cfl.observe(result.iterations, report.density_rms, report.second_order, newton);
    }
    result.state = solver.state();
    result.builds = solver.block_jacobian_builds();
    return result;
}
} // namespace

namespace {
// The wedge's hybrid run to 10 orders with each of two settings; empty if one did not
// converge (the caller asserts the size).
std::vector<KeptJacobianRun> converged_pair(DistributedMesh& distributed, const FlowSettings& first,
                                            const FlowSettings& second) {
    std::vector<KeptJacobianRun> runs;
    for (const FlowSettings* settings : {&first, &second}) {
        FlowSolver solver(world(), distributed, *settings);
        CflControl cfl(kept_jacobian_cfl());
        runs.push_back(run_kept_jacobian(solver, cfl, 3000));
        if (!runs.back().converged) return {};
    }
    return runs;
}

double states_difference(const DistributedMesh& distributed,
                         const std::vector<KeptJacobianRun>& runs) {
    const GasModel gas;
    return largest_scaled_difference(distributed, wedge_settings(gas), runs[0].state,
                                     runs[1].state);
}
} // namespace

TEST(FlowSolver, ASteadyJacobianKeptForSeveralNewtonIterationsChangesThePathOnly) {
    // The residual is the current second-order one whatever the operator's age, so the
    // converged states differ by the remaining residual (1e-10) times the conditioning, as
    // the hybrid's against LU-SGS above; the kept factors must save builds.
    DistributedMesh distributed = distribute_mesh(world(), test::mesh("wedge.msh"));
    const std::vector<KeptJacobianRun> runs =
        converged_pair(distributed, kept_jacobian_settings(1), kept_jacobian_settings(5));
    ASSERT_EQ(runs.size(), 2u);
    const double difference = states_difference(distributed, runs);
    if (world().is_root())
        std::printf("[ info ] wedge to 10 orders by the first-order operator: Jacobian built at "
                    "every Newton iteration %d iterations, %lld builds; kept up to 5 iterations "
                    "%d iterations, %lld builds; states differ by %.2e\n",
                    runs[0].iterations, runs[0].builds, runs[1].iterations, runs[1].builds,
                    difference);
    EXPECT_LT(difference, 1e-7);
    EXPECT_LT(2 * runs[1].builds, runs[0].builds);
}

TEST(FlowSolver, TheFrozenDissipationRoeJacobianChangesThePathOnly) {
    // The same first-order-operator Newton phase with the face blocks from Roe's flux with
    // |A| held fixed instead of finite differences: the residual is the same second-order
    // one, so the converged states agree to the remaining residual (as the kept Jacobian's
    // above); the blocks differ, so the iterations may.
    DistributedMesh distributed = distribute_mesh(world(), test::mesh("wedge.msh"));
    FlowSettings frozen = kept_jacobian_settings(1);
    ASSERT_EQ(frozen.flux, "roe");
    frozen.frozen_dissipation_jacobian = true;
    const std::vector<KeptJacobianRun> runs =
        converged_pair(distributed, kept_jacobian_settings(1), frozen);
    ASSERT_EQ(runs.size(), 2u);
    const double difference = states_difference(distributed, runs);
    if (world().is_root())
        std::printf("[ info ] wedge to 10 orders by the first-order operator: finite-difference "
                    "blocks %d iterations, frozen-dissipation Roe blocks %d; states differ by "
                    "%.2e\n",
                    runs[0].iterations, runs[1].iterations, difference);
    EXPECT_LT(difference, 1e-7);
}

TEST(FlowSolver, AKeptSteadyJacobianRestoredFromItsRecordContinuesBitForBit) {
    // What a checkpoint keeps (kept_preconditioner) builds the same factors in another
    // solver: from the same state, limiter and references both take the same next
    // iterations to the last bit. Without the record the new solver builds its factors at
    // the current state, and the iterations differ.
    DistributedMesh distributed = distribute_mesh(world(), test::mesh("wedge.msh"));
    const FlowSettings settings = kept_jacobian_settings(10);
    FlowSolver original(world(), distributed, settings);
    const CflSettings cfl_settings = kept_jacobian_cfl();
    CflControl cfl(cfl_settings);
    // Into the Newton phase, to factors built at the largest CFL number: the next
    // iterations at that number keep them while the residual falls.
    int iteration = 0;
    for (; iteration < 3000; ++iteration) {
        const FlowSolver::KeptPreconditioner kept = original.kept_preconditioner();
        if (!kept.state.empty() && kept.cfl == cfl_settings.maximum) break;
        const bool newton = original.newton_krylov_now();
        const ResidualReport report = original.iterate(cfl.current(iteration, newton), 1e-10);
        ASSERT_FALSE(report.converged);
        cfl.observe(iteration, report.density_rms, report.second_order, newton);
    }
    const FlowSolver::KeptPreconditioner kept = original.kept_preconditioner();
    ASSERT_FALSE(kept.state.empty());
    ASSERT_GT(kept.age, 0);
    auto copy_of = [&](bool restore) {
        auto solver = std::make_unique<FlowSolver>(world(), distributed, settings);
        solver->state() = original.state();
        solver->set_limiter(original.limiter_factors(), original.limiter_frozen());
        solver->set_residual_reference(original.residual_reference());
        solver->set_second_order_residual_reference(original.second_order_residual_reference());
        solver->set_iteration_count(original.iteration_count());
        if (restore) solver->restore_preconditioner(kept);
        return solver;
    };
    auto restored = copy_of(true), rebuilt = copy_of(false);
    const double cfl_number = cfl_settings.maximum;
    const long long builds = original.block_jacobian_builds();
    for (int k = 0; k < 3; ++k) {
        original.iterate(cfl_number, 1e-14);
        restored->iterate(cfl_number, 1e-14);
        rebuilt->iterate(cfl_number, 1e-14);
    }
    if (world().is_root())
        std::printf("[ info ] wedge, factors kept from iteration %d (%d Newton iterations old) "
                    "at CFL %.0f: %lld builds in the next 3 iterations\n",
                    iteration, kept.age, kept.cfl, original.block_jacobian_builds() - builds);
    EXPECT_LT(original.block_jacobian_builds() - builds, 3); // the factors did serve
    EXPECT_TRUE(original.state() == restored->state());
    EXPECT_FALSE(original.state() == rebuilt->state());
}

namespace {
// A supersonic free stream (Mach 3 along x, rho = p = 1) through a row of 12 x 3 cells
// (one layer), one cell near x = 0.5 that empty_the_cell sets to fractions of the free
// stream's density and pressure at the free stream's velocity: a blunt base's expansion
// in a start.
struct NearVacuumCell {
    DistributedMesh distributed;
    FlowSettings settings;
    Index cell = -1; // local index of the emptied cell, or -1 on the ranks without it
};

NearVacuumCell near_vacuum_cell() {
    const std::string path = output_dir() + "/row_12.su2";
    if (world().is_root()) test::write_box_su2(path, 12, 3, 1, 1.0, 0.25, 1.0 / 12);
    world().barrier();
    NearVacuumCell row{distribute_mesh(world(), path), {}, -1};
    const double speed = 3.0 * std::sqrt(row.settings.gas.gamma);
    row.settings.freestream = {1.0, {speed, 0.0, 0.0}, 1.0};
    row.settings.order = 1;
    row.settings.boundaries = {{"xmin", BoundaryKind::supersonic_inflow},
                               {"xmax", BoundaryKind::supersonic_outflow},
                               {"sides", BoundaryKind::slip_wall}};
    const Mesh& mesh = row.distributed.mesh;
    for (Index c = 0; c < mesh.owned_cell_count; ++c)
        if (norm(mesh.cell_centroid[c] - Vec3{0.5 - 1.0 / 24, 0.125, 1.0 / 24}) < 1e-9)
            row.cell = c;
    return row;
}

void empty_the_cell(FlowSolver& solver, const NearVacuumCell& row, double density_fraction,
                    double pressure_fraction) {
    if (row.cell < 0) return;
    Primitive q = row.settings.freestream;
    q.density *= density_fraction, q.pressure *= pressure_fraction;
    const FlowVector u = conservative(q, row.settings.gas);
    std::copy(u.begin(), u.end(), &solver.state()[std::size_t(row.cell) * 5]);
}

double least_pressure(const FlowSolver& solver) {
    double least = std::numeric_limits<double>::infinity();
    for (Index c = 0; c < solver.mesh().owned_cell_count; ++c)
        least = std::min(
            least, primitive(&solver.state()[std::size_t(c) * 5], solver.settings().gas).pressure);
    return -world().max(-least);
}
} // namespace

TEST(FlowSolver, ACellEmptiedToNearVacuumRefillsInAFewLuSgsIterations) {
    // The bounded update halves or doubles a cell's density and pressure at most; below
    // 1e-3 of the free stream's it may rise by that much instead. From 1e-20 of the free
    // stream, doubling alone cannot reach half the free stream's pressure in fewer than
    // log2(0.5e20) = 66 iterations (it took more than 100; on the coarse missile a base
    // corner cell at 1e-33 Pa stalled a steady run); with the allowance 19.
    NearVacuumCell row = near_vacuum_cell();
    FlowSolver solver(world(), row.distributed, row.settings);
    empty_the_cell(solver, row, 1e-20, 1e-20);
    ASSERT_LT(least_pressure(solver), 1e-19);
    int iterations = 0;
    while (iterations < 100 && least_pressure(solver) < 0.5) {
        solver.iterate(5.0);
        ++iterations;
    }
    std::printf("[ info ] a cell at 1e-20 of the free stream: %d LU-SGS iterations to half its "
                "pressure\n",
                iterations);
    EXPECT_LE(iterations, 30);
    for (int more = 0; more < 200; ++more)
        solver.iterate(5.0);
    EXPECT_NEAR(least_pressure(solver), 1.0, 1e-10); // and the free stream is its solution
}

TEST(FlowSolver, TheBlockJacobianOfACellNearVacuumIsFinite) {
    // Rho E of a cell moving at Mach 3e5 is all kinetic (p / rho E = 1.6e-11): a difference
    // of its momentum by 1e-7 of rho (|V| + c) turned the pressure negative and the block
    // NaN, and the NaN filled the block ILU (every Newton step then fell back to LU-SGS).
    // Differences in the primitive variables keep every state positive.
    NearVacuumCell row = near_vacuum_cell();
    row.settings.pseudo_time_solver = PseudoTimeSolver::newton_krylov;
    row.settings.preconditioner = "block_ilu";
    row.settings.krylov_first_order_jacobian = true; // the assembled blocks only, no products
    row.settings.flux = "ausm_plus";                 // the missile's: its sound speed of p
    FlowSolver solver(world(), row.distributed, row.settings);
    empty_the_cell(solver, row, 1e-3, 1e-13); // the free stream's velocity: Mach 3e5
    for (int iteration = 0; iteration < 3; ++iteration)
        solver.iterate(5.0);
    EXPECT_EQ(solver.krylov_fallbacks(), 0);
    EXPECT_GT(least_pressure(solver), 0.0);
}

TEST(FlowSolver, ABoundedNewtonCorrectionCutsThatCellsCflAndLeavesTheStepsAnswer) {
    // One physical step in which the free stream refills a cell emptied to 1e-3 of it: the
    // Newton corrections of that cell exceed the bound on its density and pressure change
    // step after step. Cutting that cell's pseudo-time CFL number (bounded_cell_cfl_factor)
    // changes the path, not the step's discrete equations: with and without the cut the
    // step converges to the same U^(n+1). A refill needs many bounded steps, so the cut
    // must not make the cell crawl: 16 Newton steps without the cut, 22 with it down to
    // the least CFL number 30, 60 and not converged without that floor.
    std::vector<std::vector<double>> answers;
    std::vector<int> newton_steps;
    for (double factor : {1.0, 0.3}) {
        NearVacuumCell row = near_vacuum_cell();
        row.settings.pseudo_time_solver = PseudoTimeSolver::newton_krylov;
        row.settings.preconditioner = "block_ilu";
        row.settings.preconditioner_per_physical_step = true;
        row.settings.krylov_iterations = 20;
        row.settings.krylov_tolerance = 1e-3;
        row.settings.bounded_cell_cfl_factor = factor;
        FlowSolver solver(world(), row.distributed, row.settings);
        empty_the_cell(solver, row, 1e-3, 1e-3);
        const double dt = 2.0 * (1.0 / 12) / (3.0 + 1.0) / std::sqrt(1.4); // physical CFL 2
        solver.begin_physical_step(dt);
        int steps = 0;
        while (steps < 60 && solver.iterate(1000.0).relative > 1e-11)
            ++steps;
        solver.end_physical_step();
        std::printf("[ info ] bounded_cell_cfl_factor %g: %d Newton steps, %lld with a cut\n",
                    factor, steps, solver.bounded_cell_cfl_cuts());
        EXPECT_LT(steps, 60) << "factor " << factor;
        EXPECT_EQ(solver.bounded_cell_cfl_cuts() > 0, factor < 1.0) << "factor " << factor;
        answers.push_back(gather_global(row.distributed, solver.state(), 5));
        newton_steps.push_back(steps);
    }
    EXPECT_LE(newton_steps[1], 2 * newton_steps[0]);
    EXPECT_LT(max_relative_difference(answers[1], answers[0]), 1e-9);
}

TEST(FlowSolver, TheLargestDensityResidualIsNamedByItsCellPlaceAndState) {
    // A uniform subsonic stream through the 12 x 3 row of equal cells, the pressure of the
    // middle row's cell near x = 0.5 raised by 20 %: that cell's mass flux changes on its
    // four interior faces, each neighbour's on one, so the largest |R_rho| / V is the
    // bumped cell's (as the brute-force maximum says), with the state of the bumped cell
    // (the residual's, before the update). The same global cell on 1 and 2 ranks.
    NearVacuumCell row = near_vacuum_cell();
    const double gamma = row.settings.gas.gamma;
    row.settings.freestream.velocity = {0.5 * std::sqrt(gamma), 0.0, 0.0}; // Mach 0.5
    FlowSolver solver(world(), row.distributed, row.settings);
    solver.set_uniform(row.settings.freestream);
    const Mesh& mesh = row.distributed.mesh;
    GlobalIndex bumped = -1;
    Vec3 centroid{};
    if (row.cell >= 0) {
        Primitive q = row.settings.freestream;
        q.pressure *= 1.2;
        const FlowVector u = conservative(q, row.settings.gas);
        std::copy(u.begin(), u.end(), &solver.state()[std::size_t(row.cell) * 5]);
        bumped = mesh.cell_global_ids.empty() ? row.cell : mesh.cell_global_ids[row.cell];
        centroid = mesh.cell_centroid[row.cell];
    }
    bumped = GlobalIndex(world().max(double(bumped)));
    solver.iterate(5.0); // evaluates the bumped state's residual, then updates
    double largest = 0.0;
    for (Index i = 0; i < mesh.owned_cell_count; ++i)
        largest = std::max(largest,
                           std::abs(solver.residual()[std::size_t(i) * 5]) / mesh.cell_volume[i]);
    largest = world().max(largest);
    const ResidualPeak peak = solver.largest_density_residual();
    EXPECT_EQ(peak.cell, bumped);
    EXPECT_EQ(peak.density_residual, largest);
    EXPECT_GT(peak.density_residual, 0.0);
    EXPECT_NEAR(peak.location.x, 0.5 - 1.0 / 24, 1e-12);
    EXPECT_NEAR(peak.location.y, 0.125, 1e-12);
    if (row.cell >= 0) {
        EXPECT_EQ(norm(peak.location - centroid), 0.0);
    }
    EXPECT_DOUBLE_EQ(peak.density, 1.0);
    EXPECT_DOUBLE_EQ(peak.pressure, 1.2);
    EXPECT_NEAR(peak.mach, 0.5 / std::sqrt(1.2), 1e-12);
}

TEST(FlowSolver, ForcesOfAUniformPressure) {
    // A uniform excess pressure dp on the closed box: no net force or moment. First order,
    // so that the wall-face pressure is the cell's (second order would see the far-field
    // ghosts' free-stream pressure in the gradients).
    DistributedMesh distributed = distribute_mesh(world(), test::mesh("freestream_box.msh"));
    FlowSettings settings;
    settings.order = 1;
    settings.freestream = {1.2, {10.0, 0.0, 0.0}, 1e5};
    settings.boundaries = {{"farfield", BoundaryKind::farfield}};
    FlowSolver solver(world(), distributed, settings);
    const double dp = 250.0;
    solver.set_uniform({1.2, {10.0, 0.0, 0.0}, 1e5 + dp});
    const ForceReport f = solver.forces("farfield", {0.3, 0.2, 0.1});
    EXPECT_LT(norm(f.force_N), 1e-10 * dp);
    EXPECT_LT(norm(f.moment_Nm), 1e-10 * dp);
    const auto cp = solver.pressure_coefficients();
    for (double value : cp)
        ASSERT_NEAR(value, dp / solver.dynamic_pressure(), 1e-9);
}

// A cell above numerics.max_mach with positive density and pressure (a near-vacuum cell,
// as Newton-Krylov can leave under a strong shock) is a divergence; at the bound it is not.
// Without a bound (a supersonic free stream) any Mach number passes.
TEST(FlowSolver, MachAboveItsBoundIsADivergence) {
    DistributedMesh distributed = distribute_mesh(world(), test::mesh("mixed_box.msh"));
    FlowSettings settings;
    settings.freestream = {1.2, {10.0, 0.0, 0.0}, 1e5};
    settings.max_mach = 10.0;
    settings.boundaries = {{"xmin", BoundaryKind::farfield},
                           {"xmax", BoundaryKind::farfield},
                           {"sides", BoundaryKind::slip_wall}};
    auto check = [&](double speed, double pressure) { // cell of global id 42
        FlowSolver solver(world(), distributed, settings);
        const Mesh& mesh = distributed.mesh;
        for (Index c = 0; c < mesh.owned_cell_count; ++c) {
            if (mesh.cell_global_ids[c] != 42) continue;
            const FlowVector u =
                conservative(Primitive{1.2, {speed, 0.0, 0.0}, pressure}, settings.gas);
            for (int k = 0; k < 5; ++k)
                solver.state()[std::size_t(c) * 5 + k] = u[k];
        }
        try {
            solver.check_state();
            return std::string();
        } catch (const FlowDivergence& error) {
            EXPECT_EQ(error.cell(), 42);
            return std::string(error.what());
        }
    };
    const double cold_sound_speed = std::sqrt(1.4 * 1e3 / 1.2); // p = 1 kPa: 34.2 m/s
    EXPECT_EQ(check(9.999 * cold_sound_speed, 1e3), "");
    const std::string fast = check(10.01 * cold_sound_speed, 1e3);
    EXPECT_NE(fast.find("Mach 10.01"), std::string::npos) << fast;
    settings.max_mach = 0.0; // no Mach bound
    EXPECT_EQ(check(1000.0 * cold_sound_speed, 1e3), "");
}

TEST(FlowSolver, DivergenceNamesTheCellAndItsLocation) {
    DistributedMesh distributed = distribute_mesh(world(), test::mesh("mixed_box.msh"));
    FlowSettings settings;
    settings.freestream = {1.2, {10.0, 0.0, 0.0}, 1e5};
    settings.boundaries = {{"xmin", BoundaryKind::farfield},
                           {"xmax", BoundaryKind::farfield},
                           {"sides", BoundaryKind::slip_wall}};
    FlowSolver solver(world(), distributed, settings);
    const Mesh& mesh = distributed.mesh;
    Index target = -1;
    for (Index c = 0; c < mesh.owned_cell_count; ++c)
        if (mesh.cell_global_ids[c] == 100) target = c;
    if (target >= 0)
        solver.state()[std::size_t(target) * 5 + 4] = -1.0; // negative energy: negative pressure
    try {
        solver.check_state();
        ADD_FAILURE() << "a negative pressure was not detected";
    } catch (const FlowDivergence& error) {
        EXPECT_EQ(error.cell(), 100);
        EXPECT_NE(std::string(error.what()).find("cell 101 at ("), std::string::npos)
            << error.what();
    }
}
