#include "structure/agard_modes.hpp"

#include "core/constants.hpp"
#include "core/error.hpp"
#include "mesh/readers/mesh_reader.hpp"
#include "mesh/text_cursor.hpp"

#include <cmath>

namespace spinflex {

ModalGrid read_agard_modes(const std::string& path, int modes) {
    TextCursor in(read_whole_file(path), path);
    in.skip_line(); // title
    const long long points = in.integer("number of grid points");
    if (points <= 0 || points > 100000) in.fail("invalid number of grid points");
    ModalGrid grid;
    grid.shapes_m.resize(modes);
    for (int mode = 0; mode < modes; ++mode) {
        in.expect("ZONE");
        in.skip_line();
        for (long long p = 0; p < points; ++p) {
            Vec3 x, d;
            x.x = in.real("x"), x.y = in.real("y"), x.z = in.real("z");
            d.x = in.real("dx"), d.y = in.real("dy"), d.z = in.real("dz");
            x *= constants::metre_per_inch;
            d *= constants::metre_per_inch;
            if (mode == 0)
                grid.points_m.push_back(x);
            else if (norm(grid.points_m[p] - x) > 1e-9)
                in.fail("grid point differs from the first zone's");
            grid.shapes_m[mode].push_back(d);
        }
    }
    // The root (y = 0) is clamped.
    for (auto& shape : grid.shapes_m)
        for (std::size_t p = 0; p < shape.size(); ++p)
            if (std::abs(grid.points_m[p].y) < 1e-12) shape[p] = Vec3{};
    return grid;
}

double generalized_mass_si(double mass_in_lbf_s2_per_in) {
    return mass_in_lbf_s2_per_in * constants::newton_per_pound_force * constants::metre_per_inch;
}

GridModeShapes::GridModeShapes(const ModalGrid& grid) {
    const int n = int(grid.points_m.size());
    Eigen::MatrixX2d centres(n, 2);
    for (int p = 0; p < n; ++p)
        centres.row(p) << grid.points_m[p].x, grid.points_m[p].y;
    for (const auto& shape : grid.shapes_m) {
        Eigen::MatrixXd values(n, 3);
        for (int p = 0; p < n; ++p)
            values.row(p) << shape[p].x, shape[p].y, shape[p].z;
        splines_.push_back(std::make_unique<ThinPlateSpline>(centres, values));
    }
}

Vec3 GridModeShapes::displacement(int mode, const Vec3& point, const std::string&) const {
    const Eigen::RowVectorXd d = splines_.at(mode)->evaluate(point.x, point.y);
    return {d[0], d[1], d[2]};
}

} // namespace spinflex
