// Uniform cell list over a set of points, for the compact support of the RBFs: a query
// visits only the points in the cells within the radius. The visiting order depends on
// the points and the query only, so every rank sums in the same order.
#pragma once

#include "core/vec3.hpp"

#include <cstdint>
#include <vector>

namespace spinflex {

class PointGrid {
  public:
    PointGrid() = default;
    PointGrid(const std::vector<Vec3>& points, double cell_size);
    // Calls visit(index, distance) for every point within radius of x.
    template <class Visit> void for_each_within(const Vec3& x, double radius, Visit&& visit) const;
    // Distance to the nearest point (infinity when there is none within max_distance).
    double nearest_distance(const Vec3& x, double max_distance) const;
    // Distance to the nearest point, however far (infinity for an empty grid).
    double nearest_distance(const Vec3& x) const;

  private:
    std::int64_t cell_of(int i, int j, int k) const {
        return (std::int64_t(k) * ny_ + j) * nx_ + i;
    }
    std::vector<Vec3> points_;
    Vec3 origin_;
    double cell_ = 1.0;
    int nx_ = 1, ny_ = 1, nz_ = 1;
    std::vector<std::int32_t> cell_offsets_, cell_points_;
};

template <class Visit>
void PointGrid::for_each_within(const Vec3& x, double radius, Visit&& visit) const {
    if (points_.empty()) return;
    auto clamp_cell = [](double value, int count) {
        return value < 0 ? 0 : (value >= count ? count - 1 : int(value));
    };
    const int i0 = clamp_cell((x.x - radius - origin_.x) / cell_, nx_),
              i1 = clamp_cell((x.x + radius - origin_.x) / cell_, nx_);
    const int j0 = clamp_cell((x.y - radius - origin_.y) / cell_, ny_),
              j1 = clamp_cell((x.y + radius - origin_.y) / cell_, ny_);
    const int k0 = clamp_cell((x.z - radius - origin_.z) / cell_, nz_),
              k1 = clamp_cell((x.z + radius - origin_.z) / cell_, nz_);
    const double radius2 = radius * radius;
    for (int k = k0; k <= k1; ++k)
        for (int j = j0; j <= j1; ++j)
            for (int i = i0; i <= i1; ++i) {
                const std::int64_t cell = cell_of(i, j, k);
                for (std::int32_t p = cell_offsets_[cell]; p < cell_offsets_[cell + 1]; ++p) {
                    const int index = cell_points_[p];
                    const Vec3 d = x - points_[index];
                    const double distance2 = dot(d, d);
                    if (distance2 < radius2) visit(index, std::sqrt(distance2));
                }
            }
}

} // namespace spinflex
