// AGARD 445.6 modal model from its grid file, thin-plate-spline shapes at arbitrary
// points, and the modal HDF5 file round trip.
#include "core/constants.hpp"
#include "core/error.hpp"
#include "structure/agard_modes.hpp"
#include "structure/grid_bilinear_shapes.hpp"
#include "structure/modal_file.hpp"
#include "structure/natural_frequencies.hpp"
#include "structure/state_space.hpp"
#include "structure/structure_config.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

using namespace spinflex;

namespace {
std::string case_file(const std::string& name) {
    return std::string(SPINFLEX_SOURCE_DIR) + "/cases/" + name;
}
} // namespace

TEST(AgardModel, FrequenciesAndGeneralizedMassInSI) {
    const StructureCase wing = read_structure_config(case_file("agard445/structure.yaml"));
    ASSERT_EQ(wing.modal.mode_count(), 4);
    const double expected_hz[] = {9.5992, 38.1650, 48.3482, 91.5448};
    AeroelasticEquations equations(wing.modal);
    const auto frequencies = natural_frequencies(equations.A(), 4);
    for (int j = 0; j < 4; ++j) {
        EXPECT_NEAR(wing.modal.generalized_masses_kg[j], 0.1129848, 5e-8); // README: 0.1129848 kg
        EXPECT_NEAR(frequencies[j].frequency_hz, expected_hz[j], 1e-9 * expected_hz[j]);
        EXPECT_EQ(frequencies[j].dominant_mode, j);
    }
}

TEST(AgardModel, InterpolatedShapesReproduceTheGridValues) {
    const ModalGrid grid = read_agard_modes(case_file("agard445/445.6-modes.dat"), 4);
    ASSERT_EQ(grid.points_m.size(), 121u);
    // Tip trailing edge at x = 0.8094 + 0.3682 m, y = 0.762 m.
    EXPECT_NEAR(grid.points_m.back().y, 0.762, 1e-9);
    EXPECT_NEAR(grid.points_m.back().x, 0.8094 + 0.3682, 1e-4);
    const GridModeShapes shapes(grid);
    for (int mode = 0; mode < 4; ++mode) {
        double largest = 0.0;
        for (const Vec3& d : grid.shapes_m[mode])
            largest = std::max(largest, norm(d));
        ASSERT_GT(largest, 0.0);
        for (std::size_t p = 0; p < grid.points_m.size(); ++p) {
            const Vec3 d = shapes.displacement(mode, grid.points_m[p], "wall");
            EXPECT_LT(norm(d - grid.shapes_m[mode][p]), 1e-10 * largest)
                << "mode " << mode + 1 << " point " << p;
        }
    }
    // The root is clamped.
    for (std::size_t p = 0; p < 11; ++p)
        EXPECT_EQ(norm(grid.shapes_m[0][p]), 0.0);
}

TEST(AgardModel, BilinearShapesHoldTheGridValuesAndLinearFields) {
    ModalGrid grid = read_agard_modes(case_file("agard445/445.6-modes.dat"), 2);
    const GridBilinearShapes shapes(grid);
    for (int mode = 0; mode < 2; ++mode)
        for (std::size_t p = 0; p < grid.points_m.size(); ++p)
            EXPECT_LT(
                norm(shapes.displacement(mode, grid.points_m[p], "wall") - grid.shapes_m[mode][p]),
                1e-15)
                << "mode " << mode + 1 << " point " << p;
    // A field linear in (x, y) is reproduced between the grid points, on the grid's
    // planform (straight edges through its root and tip rows' end points; the root row
    // ends at x = 21.96 in, 0.9 mm before the wing's trailing edge at 21.996 in).
    const auto linear = [](double x, double y) { return Vec3{0.1 + 0.3 * x, -0.2 * y, x - 2 * y}; };
    for (std::size_t p = 0; p < grid.points_m.size(); ++p)
        grid.shapes_m[1][p] = linear(grid.points_m[p].x, grid.points_m[p].y);
    const GridBilinearShapes linear_shapes(grid);
    for (double y : {0.0, 0.037, 0.4, 0.7501, 0.762})
        for (double fraction : {0.0, 0.013, 0.31, 0.5, 0.97, 1.0}) {
            const double leading = grid.points_m[110].x * y / 0.762;
            const double trailing =
                grid.points_m[10].x + (grid.points_m[120].x - grid.points_m[10].x) * y / 0.762;
            const double chord = trailing - leading;
            const double x = leading + fraction * chord;
            EXPECT_LT(norm(linear_shapes.displacement(1, {x, y, 0.01}, "wall") - linear(x, y)),
                      1e-12)
                << "y " << y << " chord fraction " << fraction;
        }
    // Outside the span: the tip row's values.
    EXPECT_LT(norm(linear_shapes.displacement(1, {0.8094, 0.8, 0}, "wall") - linear(0.8094, 0.762)),
              1e-12);
}

TEST(AgardModel, AnUnknownInterpolationIsAnErrorNamingTheKeyAndItsChoices) {
    const std::string path = testing::TempDir() + "structure_unknown_interpolation.yaml";
    std::ofstream(path) << "structure:\n  model: grid\n  grid:\n    file: "
                        << case_file("agard445/445.6-modes.dat")
                        << "\n    modes: 1\n    frequencies_hz: [9.6]\n"
                           "    generalized_mass_lbf_s2_per_in: 1.0\n    interpolation: cubic\n";
    try {
        read_structure_config(path);
        FAIL() << "an unknown interpolation was accepted";
    } catch (const Error& error) {
        const std::string message = error.what();
        EXPECT_NE(message.find("interpolation"), std::string::npos) << message;
        EXPECT_NE(message.find("thin_plate_spline, bilinear"), std::string::npos) << message;
        EXPECT_NE(message.find(path), std::string::npos) << message;
    }
}

TEST(ThinPlateSpline, ReproducesLinearFieldsEverywhere) {
    Eigen::MatrixX2d centres(30, 2);
    Eigen::MatrixXd values(30, 1);
    for (int i = 0; i < 30; ++i) {
        centres.row(i) << std::cos(1.7 * i) * (0.2 + 0.03 * i), std::sin(2.3 * i) * 0.5 + 0.01 * i;
        values(i, 0) = 0.3 - 1.2 * centres(i, 0) + 0.7 * centres(i, 1);
    }
    const ThinPlateSpline spline(centres, values);
    for (double x : {-0.7, 0.0, 0.4, 1.3})
        for (double y : {-0.5, 0.2, 0.9})
            EXPECT_NEAR(spline.evaluate(x, y)[0], 0.3 - 1.2 * x + 0.7 * y, 1e-10);
}

TEST(ModalFile, RoundTripKeepsTheModelExactly) {
    const StructureCase missile = read_structure_config(case_file("missile/structure.yaml"));
    const std::string path = testing::TempDir() + "modal_round_trip.h5";
    write_modal_file(path, missile.modal);
    const ModalModel read = read_modal_file(path);
    EXPECT_EQ(read.frequencies_rad_per_s, missile.modal.frequencies_rad_per_s);
    EXPECT_EQ(read.generalized_masses_kg, missile.modal.generalized_masses_kg);
    EXPECT_EQ(read.lumped.masses_kg, missile.modal.lumped.masses_kg);
    ASSERT_EQ(read.lumped.shapes.size(), 8u);
    for (int j = 0; j < 8; ++j)
        for (std::size_t i = 0; i < read.lumped.count(); ++i) {
            EXPECT_EQ(read.lumped.shapes[j][i].y, missile.modal.lumped.shapes[j][i].y);
            EXPECT_EQ(read.lumped.shapes[j][i].z, missile.modal.lumped.shapes[j][i].z);
        }
    // The model read back gives the same spinning frequencies.
    AeroelasticEquations a(missile.modal), b(read);
    AngularMotion spin;
    spin.omega_rad_per_s = Eigen::Vector3d(31.3, 0, 0);
    a.set_motion(spin);
    b.set_motion(spin);
    EXPECT_EQ(a.A(), b.A());
}
