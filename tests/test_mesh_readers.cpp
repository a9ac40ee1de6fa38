// Mesh readers and face-based geometry on the mixed-element box and the wedge.
#include "mesh/quality.hpp"
#include "mesh/readers/mesh_reader.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace spinflex;

namespace {

void expect_same_mesh(const Mesh& a, const Mesh& b) {
    ASSERT_EQ(a.cell_count(), b.cell_count());
    ASSERT_EQ(a.node_count(), b.node_count());
    ASSERT_EQ(a.interior_face_count, b.interior_face_count);
    ASSERT_EQ(a.boundary_face_count(), b.boundary_face_count());
    for (Index c = 0; c < a.cell_count(); ++c) {
        EXPECT_EQ(a.cell_types[c], b.cell_types[c]);
        // ASCII files round coordinates to about 16 digits: 1e-12 relative is round-off,
        // while a node-order error would change a volume by O(1).
        ASSERT_NEAR(a.cell_volume[c], b.cell_volume[c], 1e-12 * std::abs(a.cell_volume[c]))
            << "cell " << c;
    }
    for (const std::string& name : a.marker_names) {
        EXPECT_GE(b.marker_index(name), 0) << name;
        EXPECT_NEAR(marker_area(a, name), marker_area(b, name), 1e-13 * marker_area(a, name))
            << name;
    }
}

} // namespace

TEST(MeshReaders, GmshAsciiBinaryAndSu2GiveTheSameMesh) {
    const Mesh ascii = read_mesh(test::mesh("mixed_box.msh"));
    const Mesh binary = read_mesh(test::mesh("mixed_box.bin.msh"));
    const Mesh su2 = read_mesh(test::mesh("mixed_box.su2"));
    expect_same_mesh(ascii, binary);
    expect_same_mesh(ascii, su2);
}

TEST(MeshGeometry, MixedBoxHasAllCellTypesExactVolumeAndClosedCells) {
    const Mesh mesh = read_mesh(test::mesh("mixed_box.msh"));
    const MeshQuality q = assess(mesh);
    for (int t = 0; t < cell_type_count; ++t)
        EXPECT_GT(q.cells_by_type[t], 0) << name(CellType(t));
    // The box [0,3] x [0,1] x [0,1]: volumes sum to 3 m^3 up to round-off.
    EXPECT_NEAR(q.total_volume, 3.0, 1e-13);
    for (Index c = 0; c < mesh.cell_count(); ++c)
        EXPECT_LT(closure_error(mesh, c), 1e-12) << "cell " << c;
    EXPECT_NEAR(marker_area(mesh, "xmin"), 1.0, 1e-13);
    EXPECT_NEAR(marker_area(mesh, "xmax"), 1.0, 1e-13);
    EXPECT_NEAR(marker_area(mesh, "sides"), 12.0, 1e-12);
    // Centroids: the volume-weighted mean is the box centre.
    Vec3 moment;
    for (Index c = 0; c < mesh.cell_count(); ++c)
        moment += mesh.cell_centroid[c] * mesh.cell_volume[c];
    EXPECT_NEAR(moment.x / 3.0, 1.5, 1e-13);
    EXPECT_NEAR(moment.y / 3.0, 0.5, 1e-13);
    EXPECT_NEAR(moment.z / 3.0, 0.5, 1e-13);
}

TEST(MeshGeometry, BoundaryAreaVectorsCloseTheDomain) {
    // Sum of outward boundary area vectors of a closed domain is zero.
    for (const char* file : {"mixed_box.msh", "wedge.msh", "freestream_box.msh"}) {
        const Mesh mesh = read_mesh(test::mesh(file));
        Vec3 sum;
        double total = 0.0;
        for (Index f = mesh.interior_face_count; f < mesh.face_count(); ++f) {
            sum += mesh.face_area_vector[f];
            total += norm(mesh.face_area_vector[f]);
        }
        EXPECT_LT(norm(sum) / total, 1e-14) << file;
    }
}

TEST(MeshGeometry, WedgeVolumeAndRampAreaAreExact) {
    const Mesh mesh = read_mesh(test::mesh("wedge.msh"));
    const double tan10 = std::tan(10.0 * 3.14159265358979323846 / 180.0);
    const double thickness = 0.05;
    EXPECT_NEAR(assess(mesh).total_volume, thickness * (1.5 - 0.5 * tan10), 1e-14);
    EXPECT_NEAR(marker_area(mesh, "wall"), thickness * (0.5 + 1.0 / std::cos(std::atan(tan10))),
                1e-14);
}

TEST(MeshGeometry, RecomputedGeometryAfterTranslationIsUnchanged) {
    Mesh mesh = read_mesh(test::mesh("mixed_box.msh"));
    const auto volumes = mesh.cell_volume;
    for (Vec3& x : mesh.nodes)
        x += Vec3{10.0, -3.0, 2.0};
    compute_geometry(mesh);
    for (Index c = 0; c < mesh.cell_count(); ++c)
        EXPECT_NEAR(mesh.cell_volume[c], volumes[c], 1e-13 * volumes[c]);
}
