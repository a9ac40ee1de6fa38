# Structural model of the AGARD 445.6 weakened wing: the first four measured modes on
# the 11 x 11 grid (445.6-modes.dat, inches, mass-normalized to 1 lbf s^2/in), the
# measured natural frequencies, no structural damping (cases/agard445/README.md). As
# structure.yaml but the shapes reach the CFD wall by piecewise-linear interpolation in
# chord fraction and span instead of the thin-plate spline (interpolation_check_bilinear.yaml).
structure:
  model: grid
  grid:
    file: 445.6-modes.dat
    modes: 4
    frequencies_hz: [9.5992, 38.1650, 48.3482, 91.5448]
    generalized_mass_lbf_s2_per_in: 1.0
    damping_ratio: 0.0
    interpolation: bilinear
