// AGARD 445.6 modal data on its 11 x 11 structural grid (file format of
// cases/agard445/445.6-modes.dat: inches, shapes mass-normalized to 1 lbf s^2/in), the
// modal model in SI, and the mode shapes at CFD wall points by thin-plate splines in
// the wing plane (x, y). The root row is treated as clamped (set to zero).
#pragma once

#include "structure/modal_model.hpp"
#include "structure/thin_plate_spline.hpp"

#include <memory>
#include <string>
#include <vector>

namespace spinflex {

struct ModalGrid {
    std::vector<Vec3> points_m;
    std::vector<std::vector<Vec3>> shapes_m; // [mode][point]
};

// Reads the first `modes` zones; lengths are converted with metre_per_inch.
ModalGrid read_agard_modes(const std::string& path, int modes);

// Generalized mass of the shapes in SI when they were normalized to `mass_in_lbf_s2_per_in`
// with inch displacements and are now in metres: M_SI = M_in * N/lbf * m/in.
double generalized_mass_si(double mass_in_lbf_s2_per_in);

class GridModeShapes final : public ModeShapeField {
  public:
    explicit GridModeShapes(const ModalGrid& grid);
    int mode_count() const override { return int(splines_.size()); }
    Vec3 displacement(int mode, const Vec3& point, const std::string& part) const override;

  private:
    std::vector<std::unique_ptr<ThinPlateSpline>> splines_; // one per mode, 3 fields
};

} // namespace spinflex
