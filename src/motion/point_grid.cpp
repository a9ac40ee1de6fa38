#include "motion/point_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace spinflex {

PointGrid::PointGrid(const std::vector<Vec3>& points, double cell_size) : points_(points) {
    if (points.empty()) return;
    Vec3 low = points[0], high = points[0];
    for (const Vec3& p : points) {
        low = {std::min(low.x, p.x), std::min(low.y, p.y), std::min(low.z, p.z)};
        high = {std::max(high.x, p.x), std::max(high.y, p.y), std::max(high.z, p.z)};
    }
    // At most about 2 million cells: a huge radius falls back to few cells.
    const double extent = std::max({high.x - low.x, high.y - low.y, high.z - low.z, 1e-12});
    cell_ = std::max(cell_size, extent / 128.0);
    origin_ = low;
    nx_ = int((high.x - low.x) / cell_) + 1;
    ny_ = int((high.y - low.y) / cell_) + 1;
    nz_ = int((high.z - low.z) / cell_) + 1;
    const std::int64_t cells = std::int64_t(nx_) * ny_ * nz_;
    std::vector<std::int64_t> cell_of_point(points.size());
    cell_offsets_.assign(cells + 1, 0);
    for (std::size_t p = 0; p < points.size(); ++p) {
        const int i = std::min(nx_ - 1, int((points[p].x - low.x) / cell_));
        const int j = std::min(ny_ - 1, int((points[p].y - low.y) / cell_));
        const int k = std::min(nz_ - 1, int((points[p].z - low.z) / cell_));
        cell_of_point[p] = cell_of(i, j, k);
        ++cell_offsets_[cell_of_point[p] + 1];
    }
    for (std::int64_t c = 0; c < cells; ++c)
        cell_offsets_[c + 1] += cell_offsets_[c];
    cell_points_.resize(points.size());
    std::vector<std::int32_t> fill(cell_offsets_.begin(), cell_offsets_.end() - 1);
    for (std::size_t p = 0; p < points.size(); ++p)
        cell_points_[fill[cell_of_point[p]]++] = std::int32_t(p);
}

double PointGrid::nearest_distance(const Vec3& x, double max_distance) const {
    double best = std::numeric_limits<double>::infinity();
    for_each_within(x, max_distance,
                    [&](int, double distance) { best = std::min(best, distance); });
    return best;
}

} // namespace spinflex

namespace spinflex {

double PointGrid::nearest_distance(const Vec3& x) const {
    if (points_.empty()) return std::numeric_limits<double>::infinity();
    // Search radii doubling from one cell: the first hit within the radius is the nearest
    // (a point closer than the radius is always visited).
    for (double radius = cell_;; radius *= 2.0) {
        const double found = nearest_distance(x, radius);
        if (found < radius) return found;
        if (radius > 1e3 * cell_ * (nx_ + ny_ + nz_)) return found;
    }
}

} // namespace spinflex
