#include "structure/grid_bilinear_shapes.hpp"

#include "core/error.hpp"

#include <algorithm>
#include <cmath>

namespace spinflex {
namespace {

// Index i of the interval [v_i, v_i+1] holding value (clamped to the ends) and the
// fraction of the way through it.
std::pair<std::size_t, double> bracket(const std::vector<double>& v, double value) {
    if (value <= v.front()) return {0, 0.0};
    if (value >= v.back()) return {v.size() - 2, 1.0};
    const std::size_t i = std::size_t(std::upper_bound(v.begin(), v.end(), value) - v.begin()) - 1;
    return {i, (value - v[i]) / (v[i + 1] - v[i])};
}

} // namespace

GridBilinearShapes::GridBilinearShapes(const ModalGrid& grid) : grid_(grid) {
    const auto& points = grid_.points_m;
    const double same_y_m = 1e-9;
    for (std::size_t p = 0; p < points.size();) {
        std::size_t end = p;
        while (end < points.size() && std::abs(points[end].y - points[p].y) < same_y_m)
            ++end;
        const double leading = points[p].x, trailing = points[end - 1].x;
        Station station{points[p].y, p, leading, trailing, {}};
        if (end - p < 2 || !(trailing > leading))
            throw Error("modal grid: the row at y = " + std::to_string(station.y_m) +
                        " m needs at least two points from the leading to the trailing edge");
        for (std::size_t q = p; q < end; ++q) {
            station.chord_fractions.push_back((points[q].x - leading) / (trailing - leading));
            if (q > p && !(station.chord_fractions.back() > station.chord_fractions[q - p - 1]))
                throw Error("modal grid: the row at y = " + std::to_string(station.y_m) +
                            " m is not ordered from the leading to the trailing edge");
        }
        if (!stations_.empty() && !(station.y_m > stations_.back().y_m))
            throw Error("modal grid: the spanwise rows are not ordered by increasing y");
        stations_.push_back(std::move(station));
        p = end;
    }
    if (stations_.size() < 2) throw Error("modal grid: needs at least two spanwise rows");
    for (const Station& station : stations_)
        station_y_m_.push_back(station.y_m);
}

Vec3 GridBilinearShapes::along_station(int mode, const Station& station,
                                       double chord_fraction) const {
    const auto [i, f] = bracket(station.chord_fractions, chord_fraction);
    const auto& shape = grid_.shapes_m.at(mode);
    return shape[station.first + i] * (1 - f) + shape[station.first + i + 1] * f;
}

Vec3 GridBilinearShapes::displacement(int mode, const Vec3& point, const std::string&) const {
    const auto [j, t] = bracket(station_y_m_, point.y);
    const Station& inner = stations_[j];
    const Station& outer = stations_[j + 1];
    // The local chord between the two rows: straight leading and trailing edges.
    const double leading = inner.leading_m + t * (outer.leading_m - inner.leading_m);
    const double trailing = inner.trailing_m + t * (outer.trailing_m - inner.trailing_m);
    const double chord_fraction = (point.x - leading) / (trailing - leading);
    return along_station(mode, inner, chord_fraction) * (1 - t) +
           along_station(mode, outer, chord_fraction) * t;
}

} // namespace spinflex
