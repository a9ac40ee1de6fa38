// The coarse missile and AGARD 445.6 meshes: valid cells and marker areas against the
// geometry of cases/missile/README.md and cases/agard445/README.md.
//
// Tolerances: a surface of radius r meshed with flat triangles of edge h loses about
// (h/r)^2/24 of its area; h = 0.035 m on the r = 0.1 m body gives 0.5 %, so 1.5 % is
// allowed for the body. Fins and wing are flat (planform exact); their bevelled edges,
// thickness and tips add up to about 1.5 %, so 2.5 % is allowed. Planar far-field
// faces are exact to round-off; the far-field cylinder (h ~ 0.6 m, r = 2.5 m) loses
// about 0.25 %.
#include "mesh/quality.hpp"
#include "mesh/readers/mesh_reader.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace spinflex;

namespace {
constexpr double pi = 3.14159265358979323846;
}

TEST(MissileMesh, CoarseLevelIsValidAndMatchesTheGeometry) {
    const Mesh mesh = read_mesh(test::mesh("missile_coarse.msh"));
    const MeshQuality q = assess(mesh);
    EXPECT_GE(q.cells_by_type[0], 60000);
    EXPECT_LE(mesh.cell_count(), 100000);
    EXPECT_EQ(q.non_positive_cells, 0);
    EXPECT_LT(q.max_closure_error, 1e-12);

    const double radius = 0.1, length = 4.74, nose = 0.7;
    const double ogive = (radius * radius + nose * nose) / (2 * radius);
    // Tangent ogive surface: 2 pi [rho L + (R - rho) rho asin(L / rho)].
    const double nose_area =
        2 * pi * (ogive * nose + (radius - ogive) * ogive * std::asin(nose / ogive));
    const double body_area = nose_area + 2 * pi * radius * (length - nose) + pi * radius * radius;
    // Fin roots cover about 0.8 x chord x thickness of the body each.
    const double fin_roots = 4 * 0.8 * (0.2 * 0.006 + 0.4 * 0.008);
    EXPECT_NEAR(marker_area(mesh, "wall_body"), body_area - fin_roots, 0.015 * body_area);

    const double head_planform = 0.5 * (0.20 + 0.06) * 0.14;
    const double tail_chord_tip = 0.40 - 0.25 * std::tan(35 * pi / 180);
    const double tail_planform = 0.5 * (0.40 + tail_chord_tip) * 0.25;
    EXPECT_NEAR(marker_area(mesh, "wall_head_fins"), 8 * head_planform, 0.025 * 8 * head_planform);
    EXPECT_NEAR(marker_area(mesh, "wall_tail_fins"), 8 * tail_planform, 0.025 * 8 * tail_planform);
    EXPECT_NEAR(marker_area(mesh, "wall"),
                marker_area(mesh, "wall_body") + marker_area(mesh, "wall_head_fins") +
                    marker_area(mesh, "wall_tail_fins"),
                1e-12);

    const double far_radius = 2.5, far_length = 0.5 + length + 1.5;
    const double far_area = 2 * pi * far_radius * far_length + 2 * pi * far_radius * far_radius;
    EXPECT_NEAR(marker_area(mesh, "farfield"), far_area, 0.01 * far_area);
}

TEST(AgardMesh, CoarseLevelIsValidAndMatchesTheGeometry) {
    const Mesh mesh = read_mesh(test::mesh("agard445_coarse.msh"));
    const MeshQuality q = assess(mesh);
    EXPECT_EQ(q.non_positive_cells, 0);
    EXPECT_LT(q.max_closure_error, 1e-12);
    const double root = 0.5587, tip = 0.3682, span = 0.762, tip_le = 0.8094;
    const double planform = 0.5 * (root + tip) * span;
    EXPECT_NEAR(marker_area(mesh, "wall"), 2 * planform, 0.025 * 2 * planform);
    // Symmetry plane: the box face less the root section (area about 0.68 t c).
    const double far = 10 * root;
    const double face = (tip_le + tip + 2 * far) * (2 * far);
    const double root_section = 0.68 * 0.04 * root * root;
    EXPECT_NEAR(marker_area(mesh, "symmetry"), face - root_section, 0.05 * root_section);
    const double y_extent = span + far;
    const double far_area =
        face + 2 * (tip_le + tip + 2 * far) * y_extent + 2 * (2 * far) * y_extent;
    EXPECT_NEAR(marker_area(mesh, "farfield"), far_area, 1e-9 * far_area);
}
