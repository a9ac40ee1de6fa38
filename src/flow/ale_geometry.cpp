#include "flow/ale_geometry.hpp"

namespace spinflex {
namespace {

// Exact swept volume of a triangle whose vertices move linearly.
double triangle_sweep(const Vec3& a0, const Vec3& b0, const Vec3& c0, const Vec3& a1,
                      const Vec3& b1, const Vec3& c1) {
    const Vec3 am = (a0 + a1) * 0.5, bm = (b0 + b1) * 0.5, cm = (c0 + c1) * 0.5;
    const Vec3 s0 = 0.5 * cross(b0 - a0, c0 - a0);
    const Vec3 sm = 0.5 * cross(bm - am, cm - am);
    const Vec3 s1 = 0.5 * cross(b1 - a1, c1 - a1);
    const Vec3 mean_motion = ((a1 - a0) + (b1 - b0) + (c1 - c0)) * (1.0 / 3.0);
    return dot(mean_motion, (s0 + 4.0 * sm + s1) * (1.0 / 6.0));
}

} // namespace

std::vector<double> swept_volumes(const Mesh& mesh, const std::vector<Vec3>& x0,
                                  const std::vector<Vec3>& x1) {
    std::vector<double> swept(mesh.face_count(), 0.0);
    for (Index f = 0; f < mesh.face_count(); ++f) {
        const auto face = mesh.nodes_of_face(f);
        if (face.size() == 3) {
            swept[f] = triangle_sweep(x0[face[0]], x0[face[1]], x0[face[2]], x1[face[0]],
                                      x1[face[1]], x1[face[2]]);
            continue;
        }
        const Vec3 c0 = (x0[face[0]] + x0[face[1]] + x0[face[2]] + x0[face[3]]) * 0.25;
        const Vec3 c1 = (x1[face[0]] + x1[face[1]] + x1[face[2]] + x1[face[3]]) * 0.25;
        double sum = 0.0;
        for (int i = 0; i < 4; ++i) {
            const Index a = face[i], b = face[(i + 1) % 4];
            sum += triangle_sweep(c0, x0[a], x0[b], c1, x1[a], x1[b]);
        }
        swept[f] = sum;
    }
    return swept;
}

} // namespace spinflex
