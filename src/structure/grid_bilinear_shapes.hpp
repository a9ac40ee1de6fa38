// Mode shapes of a tabulated wing grid (AGARD 445.6's 11 x 11) interpolated piecewise
// linearly along each chordwise row, in chord fraction, and linearly between the spanwise
// rows: a second interpolant beside the thin-plate spline (agard_modes.hpp), independent
// of it, to measure how much the flutter point depends on the interpolation of the grid
// shapes to the CFD wall. Reproduces the grid values at the grid points and any field
// linear in (x, y) everywhere on a planform with straight leading and trailing edges.
// Points outside the grid's span or chord take the value at the nearest edge.
#pragma once

#include "structure/agard_modes.hpp"

#include <vector>

namespace spinflex {

class GridBilinearShapes final : public ModeShapeField {
  public:
    // The grid's points must come in rows of equal y (spanwise stations, y increasing),
    // each row ordered from the leading to the trailing edge.
    explicit GridBilinearShapes(const ModalGrid& grid);
    int mode_count() const override { return int(grid_.shapes_m.size()); }
    Vec3 displacement(int mode, const Vec3& point, const std::string& part) const override;

  private:
    struct Station {
        double y_m;
        std::size_t first;            // index of the row's first point in the grid
        double leading_m, trailing_m; // x of its first and last points
        std::vector<double> chord_fractions;
    };
    Vec3 along_station(int mode, const Station& station, double chord_fraction) const;

    ModalGrid grid_;
    std::vector<Station> stations_;
    std::vector<double> station_y_m_;
};

} // namespace spinflex
