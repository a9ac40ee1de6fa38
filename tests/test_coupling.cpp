// The coupled aeroelastic step on 1 or 2 ranks (tiny missile mesh): frames and wall-only
// generalized forces, the wall-face pressure, the structure-only loop against the exact
// solution of the spinning modal equations, the grid speeds of the first step from an
// initial deformation, and the energy balance of the coupled loop.
#include "core/constants.hpp"
#include "coupling/aeroelastic_step.hpp"
#include "coupling/moving_parts.hpp"
#include "mpi_test_support.hpp"
#include "structure/exact_integrator.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>

using namespace spinflex;
using spinflex::test::output_dir;
using spinflex::test::world;

namespace {

std::string source_file(const std::string& name) {
    return std::string(SPINFLEX_SOURCE_DIR) + "/" + name;
}

// A case file in the test folder (every rank writes the same text, rank 0 is enough).
ConfigSection case_of(const std::string& name, const std::string& text) {
    const std::string path =
        output_dir() + "/" + name + "_" + std::to_string(world().size()) + ".yaml";
    if (world().is_root()) std::ofstream(path) << text;
    world().barrier();
    return ConfigSection::load(path);
}

// The tiny missile at M 2.5, cheap numerics (the flow does not matter to most tests).
std::string missile_case(
    const std::string& motion, const std::string& aeroelastic, double time_step = 2e-4,
    const std::string& numerics = "{flux: ausm_plus, order: 1, pseudo_time_solver: lu_sgs}",
    int subiterations = 1) {
    return "mesh: {file: " + test::mesh("missile_tiny.msh") +
           "}\n"
           "freestream: {mach: 2.5, pressure: 35600.0, temperature: 236.15, "
           "angle_of_attack_deg: 2.07}\n"
           "numerics: " +
           numerics +
           "\n"
           "boundaries: {wall: slip_wall, farfield: farfield}\n"
           "time: {mode: unsteady, time_step: " +
           std::to_string(time_step) +
           ", steps: 1000, cfl: 5, max_subiterations: " + std::to_string(subiterations) +
           ", subiteration_drop_orders: 12}\n"
           "motion: " +
           motion + "\nstructure: {file: " + source_file("cases/missile/structure.yaml") +
           "}\naeroelastic: " + aeroelastic + "\n";
}

// Everything a coupled run holds, in the order the app builds it.
struct CoupledRun {
    DistributedMesh mesh;
    FlowCase flow;
    CoupledCase coupled;
    MovingParts parts;
    std::unique_ptr<FlowSolver> solver;
    std::unique_ptr<AeroelasticStep> step;

    explicit CoupledRun(const ConfigSection& root)
        : mesh(distribute_mesh(world(), root.section("mesh").file_path("file"))),
          flow(read_flow_case(root)), coupled(read_coupled_case(root, flow)),
          parts(make_moving_parts(world(), mesh, flow, &coupled)) {
        solver = std::make_unique<FlowSolver>(world(), mesh, flow.flow);
        step = std::make_unique<AeroelasticStep>(world(), *solver, flow.time, parts.motion.get(),
                                                 parts.rigid, parts.modal.get(),
                                                 parts.structure.get(), coupled.aeroelastic);
    }
};

// A "mode" that translates the wall along the body z axis everywhere, and a huge
// displacement on any other marker (which must never enter Q).
class RigidTranslation final : public ModeShapeField {
  public:
    int mode_count() const override { return 1; }
    Vec3 displacement(int, const Vec3&, const std::string& part) const override {
        return part.rfind("wall", 0) == 0 ? Vec3{0, 0, 1} : Vec3{1e9, 1e9, 1e9};
    }
};

// Wall faces of the rank: sum over them of x . S (S into the body) gives -3 V_body.
double body_volume(const Mesh& mesh) {
    double sum = 0.0;
    for (Index f = mesh.interior_face_count; f < mesh.face_count(); ++f)
        if (mesh.marker_names[mesh.face_marker[f]].rfind("wall", 0) == 0)
            sum += dot(mesh.face_centroid[f], mesh.face_area_vector[f]);
    return -world().sum(sum) / 3.0;
}

} // namespace

TEST(ModalInterface, RigidTranslationGivesTheBodyZForceInAnyRollAndOnlyTheWall) {
    DistributedMesh distributed = distribute_mesh(world(), test::mesh("missile_tiny.msh"));
    const RigidTranslation shape;
    MeshMotionSettings settings;
    settings.centre_of_mass_m = {2.4, 0.0, 0.0};
    const double quarter_turn = 0.5 * constants::pi;
    settings.rigid = constant_spin(quarter_turn); // rolled 90 degrees at t = 1 s
    MeshMotion motion(world(), distributed, settings);
    const ModalInterface interface(world(), distributed.mesh, shape, {0}, "wall",
                                   motion.wall_nodes());
    const Mesh& mesh = distributed.mesh;
    const double V = body_volume(mesh);
    ASSERT_GT(V, 0.1); // the missile's volume, about 0.15 m^3

    // p = p_inf + a + b . x (body frame): exact force -b V (divergence theorem; the face
    // centroid rule is exact for a linear pressure on flat faces), whatever p_inf.
    const double p_inf = 35600.0, a = 150.0;
    const Eigen::Vector3d b(20.0, -35.0, 60.0); // Pa/m
    auto surface = [&](const Eigen::Matrix3d& T, const Vec3& cg) {
        std::vector<double> p(mesh.boundary_face_count());
        for (Index k = 0; k < mesh.boundary_face_count(); ++k) {
            const Vec3 x = mesh.face_centroid[mesh.interior_face_count + k] - cg;
            const Eigen::Vector3d body = T.transpose() * Eigen::Vector3d(x.x, x.y, x.z);
            p[k] = p_inf + a + b.dot(body + Eigen::Vector3d(cg.x, cg.y, cg.z));
        }
        return p;
    };
    const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
    const double Q0 = interface.generalized_forces(mesh, surface(I, {}), p_inf, I)[0];
    EXPECT_NEAR(Q0, -b.z() * V, 1e-9 * std::abs(b.z() * V));

    motion.update(1.0, std::vector<Vec3>(motion.wall_nodes().size()));
    const Eigen::Matrix3d T = body_to_inertial(settings.rigid(1.0).attitude);
    EXPECT_NEAR(T(1, 2), -1.0, 1e-15); // the body z axis is now the inertial -y axis
    // The same flow seen from the body (the pressure turns with it): the same Q.
    const double Q_rolled =
        interface.generalized_forces(mesh, surface(T, settings.centre_of_mass_m), p_inf, T)[0];
    EXPECT_NEAR(Q_rolled, Q0, 1e-9 * std::abs(Q0));
    // A pressure fixed in the inertial frame: Q is the force along the body z axis (-y).
    const auto inertial = surface(I, {});
    const double Q_inertial = interface.generalized_forces(mesh, inertial, p_inf, T)[0];
    EXPECT_NEAR(Q_inertial, b.y() * V, 1e-9 * std::abs(b.y() * V));
    // p_inf cancels on the closed wall.
    std::vector<double> shifted = inertial;
    for (double& p : shifted)
        p += 1e4;
    EXPECT_NEAR(interface.generalized_forces(mesh, shifted, p_inf, T)[0], Q_inertial,
                1e-9 * std::abs(b.y() * V));
}

TEST(FlowSolver, WallForceUsesTheFacePressureOfTheScheme) {
    // A linear pressure field on the tiny missile (limiter off): the wall force from the
    // face pressure the wall flux uses is the sum of (p_c + grad p . (x_f - x_c)) S over
    // the wall, and closer to the exact -b V than the owner cells' pressure (which is one
    // half cell off, O(h)). The wall ghost (the cell's pressure at the face centroid) biases
    // the face pressure too, so it is not exact; see docs/design.md.
    DistributedMesh distributed = distribute_mesh(world(), test::mesh("missile_tiny.msh"));
    FlowSettings settings;
    settings.freestream = {0.5, {700.0, 0.0, 0.0}, 35600.0};
    settings.limiter = Limiter::none;
    settings.boundaries = {{"wall", BoundaryKind::slip_wall}, {"farfield", BoundaryKind::farfield}};
    FlowSolver solver(world(), distributed, settings);
    const Mesh& mesh = distributed.mesh;
    const Vec3 b{0.0, 0.0, 2000.0}; // Pa/m
    std::vector<double>& state = solver.state();
    for (Index c = 0; c < mesh.cell_count(); ++c) {
        const FlowVector u = conservative(
            {0.5, {700.0, 0.0, 0.0}, 35600.0 + dot(b, mesh.cell_centroid[c])}, settings.gas);
        std::copy(u.begin(), u.end(), state.begin() + std::ptrdiff_t(c) * 5);
    }
    const ForceReport face = solver.forces("wall", {});
    const std::vector<double>& gradients = solver.limited_gradients();
    double owner_z = 0.0, reconstructed_z = 0.0;
    for (Index f = mesh.interior_face_count; f < mesh.face_count(); ++f) {
        if (mesh.marker_names[mesh.face_marker[f]].rfind("wall", 0) != 0) continue;
        const Index o = mesh.face_owner[f];
        const double pc = dot(b, mesh.cell_centroid[o]);
        const double* g = &gradients[std::size_t(o) * 15 + 12];
        const Vec3 d = mesh.face_centroid[f] - mesh.cell_centroid[o];
        owner_z += pc * mesh.face_area_vector[f].z;
        reconstructed_z += (pc + g[0] * d.x + g[1] * d.y + g[2] * d.z) * mesh.face_area_vector[f].z;
    }
    owner_z = world().sum(owner_z), reconstructed_z = world().sum(reconstructed_z);
    const double exact = -b.z * body_volume(mesh);
    EXPECT_NEAR(face.force_N.z, reconstructed_z, 1e-6 * std::abs(exact));
    if (world().is_root())
        std::printf("[ info ] wall force of a linear pressure: exact %.4f N, face pressure %.4f N, "
                    "owner cells %.4f N\n",
                    exact, face.force_N.z, owner_z);
    EXPECT_LT(std::abs(face.force_N.z - exact), 0.5 * std::abs(owner_z - exact));
}

TEST(AeroelasticStep, StructureOnlyLoopFollowsTheExactSpinningSolution) {
    // Q = 0: the loop (predictor, broadcast, mesh motion every step, flow step, corrector,
    // broadcast) must give the trapezoidal solution of x' = A x + B q_c with the spin of
    // the case's motion section, second-order close to exp(A t).
    const double T_end = 0.012;
    double errors[2] = {};
    for (int level = 0; level < 2; ++level) {
        const double dt = 4e-4 / (1 << level);
        CoupledRun run(case_of("structure_only",
                               missile_case("{type: spin, spin_rate: 31.3}",
                                            "{modes: [1, 2, 3, 4], initial_displacement: [0.1, 0, "
                                            "0, 0], initial_velocity: [0, 2, 0, 0], "
                                            "aerodynamics: false}",
                                            dt)));
        run.step->start();
        const int steps = int(std::lround(T_end / dt));
        for (int n = 0; n < steps; ++n)
            run.step->advance();
        const StructureParticipant& structure = *run.parts.structure;
        AeroelasticEquations equations(run.coupled.structure.modal);
        AngularMotion spin;
        spin.omega_rad_per_s = {31.3, 0.0, 0.0};
        equations.set_motion(spin);
        Eigen::VectorXd x0(8);
        x0 << 0.1, 0, 0, 0, 0, 2, 0, 0;
        const Eigen::VectorXd qc = equations.centrifugal_force();
        const Eigen::VectorXd exact =
            exact_step_linear_input(equations.A(), equations.B(), x0, qc, qc, T_end);
        errors[level] =
            (structure.state() - exact).cwiseAbs().maxCoeff() / exact.cwiseAbs().maxCoeff();
        // Every rank holds the same state (broadcast).
        const std::vector<double> mine(structure.state().data(), structure.state().data() + 8);
        const auto all = world().all_gather(mine);
        for (std::size_t k = 0; k < all.size(); ++k)
            ASSERT_EQ(all[k], mine[k % 8]);
        // The wall nodes sit at T(t) (x0 + sum eta^p_j phi_j - cg) + cg for the eta that
        // moved the mesh in the last step.
        const ComponentStates saved = run.step->save();
        const std::vector<double>& eta = saved.at("motion").get("motion", "eta");
        const RigidState rigid = run.parts.rigid(T_end);
        const Eigen::Matrix3d T = body_to_inertial(rigid.attitude);
        const std::vector<Index>& nodes = run.parts.motion->wall_nodes();
        double worst = 0.0;
        for (std::size_t k = 0; k < nodes.size(); ++k) {
            Vec3 body = run.parts.motion->initial_positions()[nodes[k]];
            for (int j = 0; j < 4; ++j)
                body += run.parts.modal->node_shapes()[j][k] * eta[j];
            const Vec3 expected =
                rigid_position(T, body, run.flow.motion.centre_of_mass_m, rigid.cg_offset_m);
            worst = std::max(worst, norm(run.mesh.mesh.nodes[nodes[k]] - expected));
        }
        EXPECT_LT(world().max(worst), 1e-12);
    }
    if (world().is_root())
        std::printf("[ info ] structure-only loop: relative error %.3e (dt 4e-4 s), %.3e (2e-4 s), "
                    "ratio %.2f\n",
                    errors[0], errors[1], errors[0] / errors[1]);
    EXPECT_LT(errors[1], 2e-4);
    EXPECT_NEAR(errors[0] / errors[1], 4.0, 0.4); // second order
}

TEST(AeroelasticStep, FirstStepGridSpeedsAreThoseOfTheInitialVelocity) {
    // eta(0) != 0 is a state: the mesh is deformed to it before the flow takes its
    // geometry, and the first step moves the wall by dt eta'(0) phi (Euler predictor),
    // so the wall's grid flux is S . sum_j phi_j eta'_j(0), not S . phi eta(0) / dt.
    CoupledRun run(
        case_of("initial_state",
                missile_case("{type: none}", "{modes: [1, 2], initial_displacement: [0.5, 0], "
                                             "initial_velocity: [0, 3.0], aerodynamics: false}")));
    run.step->start();
    run.step->advance();
    const Mesh& mesh = run.mesh.mesh;
    const ModalInterface& modal = *run.parts.modal;
    double largest = 0.0, worst = 0.0;
    for (std::size_t k = 0; k < modal.wall_faces().size(); ++k) {
        const Index f = modal.wall_faces()[k];
        const double expected = dot(mesh.face_area_vector[f], modal.face_shapes()[1][k] * 3.0);
        largest = std::max(largest, std::abs(expected));
        worst = std::max(worst, std::abs(run.solver->face_grid_flux()[f] - expected));
    }
    largest = world().max(largest), worst = world().max(worst);
    ASSERT_GT(largest, 0.0);
    EXPECT_LT(worst, 2e-3 * largest);
}

TEST(AeroelasticStep, WorkOfTheGeneralizedForcesIsTheChangeOfTheJacobiIntegral) {
    // With aerodynamics on, no damping, spinning: sum_n 1/2 (Q_n + Q_(n+1)) . (eta_(n+1) -
    // eta_n) equals the change of 1/2 eta'^T M eta' + 1/2 eta^T K~ eta - q_c . eta (the
    // HLM corrector is the trapezoidal rule, exact for this balance), whatever the flow.
    CoupledRun run(case_of("energy", missile_case("{type: spin, spin_rate: 31.3}",
                                                  "{modes: [1, 2, 3, 4], initial_displacement: "
                                                  "[0.05, 0, 0, 0]}",
                                                  2e-4,
                                                  "{flux: ausm_plus, order: 2, pseudo_time_solver: "
                                                  "lu_sgs}",
                                                  3)));
    run.step->start();
    StructureParticipant& structure = *run.parts.structure;
    double work = 0.0;
    const double energy0 = structure.energy(0.0);
    Eigen::VectorXd Q = run.step->generalized_forces(), eta = structure.displacements();
    double largest_term = 0.0;
    for (int n = 0; n < 8; ++n) {
        run.step->advance();
        const Eigen::VectorXd Q1 = run.step->generalized_forces(), eta1 = structure.displacements();
        const double term = 0.5 * (Q + Q1).dot(eta1 - eta);
        work += term;
        largest_term = std::max(largest_term, std::abs(term));
        Q = Q1, eta = eta1;
    }
    if (!world().is_root()) return; // the energy is rank 0's
    const double change = structure.energy(run.step->time()) - energy0;
    std::printf("[ info ] work of Q %.9e J, change of the Jacobi integral %.9e J\n", work, change);
    ASSERT_GT(std::abs(work), 1e-6);
    EXPECT_NEAR(change, work, 1e-9 * std::abs(work) + 1e-12 * std::abs(energy0));
}

TEST(AeroelasticStep, HeldStructureMovesFromTheReleaseStep) {
    // release_step: 3 flow-only steps on the mesh deformed to eta(0), then the HLM starts
    // there (with the Q of that moment); the damping override reaches the model.
    CoupledRun run(case_of("release", missile_case("{type: none}",
                                                   "{modes: [1, 2], initial_displacement: [0.2, "
                                                   "0], release_step: 3, damping_ratio: 0.05}")));
    EXPECT_EQ(run.coupled.structure.modal.damping_ratios[0], 0.05);
    EXPECT_EQ(run.coupled.structure.modal.damping_ratios[1], 0.05);
    run.step->start();
    const Eigen::VectorXd x0 = run.parts.structure->state();
    for (int n = 0; n < 3; ++n) {
        run.step->advance();
        EXPECT_EQ(run.parts.structure->state(), x0) << "held at step " << n + 1;
        EXPECT_FALSE(run.parts.structure->released());
    }
    run.step->advance();
    EXPECT_TRUE(run.parts.structure->released());
    EXPECT_NE(run.parts.structure->state()[0], x0[0]);
    EXPECT_LT(run.parts.structure->state()[0], x0[0]); // it swings back from 0.2
}

TEST(AeroelasticStep, AStopOnQWaitsForItsResidualFloor) {
    // force_tolerance 0.5 is met by the first sub-iteration's change of Q, far from a
    // converged residual; force_stop_min_drop_orders holds such a stop back until the
    // residual has dropped that far too (and still stops on Q, before the 12 orders).
    auto steps = [](const std::string& floor) {
        CoupledRun run(case_of("force_stop" + floor,
                               missile_case("{type: none}",
                                            "{modes: [1, 2], initial_displacement: [0.2, 0], "
                                            "force_tolerance: 0.5" +
                                                floor + "}",
                                            1e-5,
                                            "{flux: ausm_plus, order: 1, pseudo_time_solver: "
                                            "lu_sgs}",
                                            20)));
        run.step->start();
        std::vector<StepReport> reports;
        for (int n = 0; n < 3; ++n)
            reports.push_back(run.step->advance());
        return reports;
    };
    const std::vector<StepReport> free = steps("");
    const std::vector<StepReport> held = steps(", force_stop_min_drop_orders: 1.5");
    for (std::size_t n = 0; n < free.size(); ++n) {
        SCOPED_TRACE("step " + std::to_string(n + 1));
        EXPECT_TRUE(free[n].force_converged);
        EXPECT_LT(free[n].residual_drop_orders, 1.5); // else the floor is not tested
        EXPECT_TRUE(held[n].force_converged);
        EXPECT_GE(held[n].residual_drop_orders, 1.5);
        EXPECT_GT(held[n].subiterations, free[n].subiterations);
        EXPECT_LE(held[n].force_change, 0.5);
    }
}

TEST(AeroelasticStep, AStepThatUsesAllItsSubiterationsSaysSo) {
    // 12 orders are out of reach of 3 LU-SGS sub-iterations: every step ends at the limit
    // (the run's log then names the cell of the largest residual).
    CoupledRun run(case_of("at_limit", missile_case("{type: none}",
                                                    "{modes: [1, 2], initial_displacement: "
                                                    "[0.2, 0]}",
                                                    1e-5,
                                                    "{flux: ausm_plus, order: 1, "
                                                    "pseudo_time_solver: lu_sgs}",
                                                    3)));
    run.step->start();
    for (int n = 1; n <= 2; ++n) {
        SCOPED_TRACE("step " + std::to_string(n));
        const StepReport report = run.step->advance();
        EXPECT_TRUE(report.at_subiteration_limit);
        EXPECT_EQ(report.subiterations, 3);
        EXPECT_LT(report.residual_drop_orders, 12.0);
    }
    const ResidualPeak peak = run.solver->largest_density_residual();
    EXPECT_GE(peak.cell, 0);
    EXPECT_GE(peak.density_residual, peak.density_rms); // a maximum is at least the RMS
    EXPECT_GT(peak.density_rms, 0.0);
}

TEST(AeroelasticStep, TheStartPhaseStopsOnItsOwnResidualDropNotOnQ) {
    // As above, force_tolerance 0.5 would end every step at its first sub-iterations; in
    // time.start's steps the start's own drop (1 order here, the run's 12) ends them, and
    // the stop on Q applies from the step after.
    std::string text =
        missile_case("{type: none}",
                     "{modes: [1, 2], initial_displacement: [0.2, 0], "
                     "force_tolerance: 0.5}",
                     1e-5, "{flux: ausm_plus, order: 1, pseudo_time_solver: lu_sgs}", 20);
    const std::string drop = "subiteration_drop_orders: 12}";
    ASSERT_NE(text.find(drop), std::string::npos);
    text.replace(text.find(drop), drop.size(),
                 "subiteration_drop_orders: 12, start: {steps: 2, subiteration_drop_orders: 1}}");
    CoupledRun run(case_of("start_phase_stop", text));
    run.step->start();
    for (int n = 1; n <= 3; ++n) {
        SCOPED_TRACE("step " + std::to_string(n));
        const StepReport report = run.step->advance();
        EXPECT_FALSE(report.at_subiteration_limit); // (a drop or Q ended it)
        if (n <= 2) {
            EXPECT_FALSE(report.force_converged);
            EXPECT_GE(report.residual_drop_orders, 1.0);
            EXPECT_LT(report.subiterations, 20); // the drop ended it, not the limit
        } else {
            EXPECT_TRUE(report.force_converged);
            EXPECT_LT(report.residual_drop_orders, 12.0);
        }
    }
}
