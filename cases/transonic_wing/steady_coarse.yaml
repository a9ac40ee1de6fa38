# The lambda-shock stress case for the steady solvers (issue 12, part 2: a transonic wing
# with a strong shock, made here): the ONERA M6 planform with a NACA 0010 section
# (cases/transonic_wing/transonic_wing.geo) at the M6's classic condition, M = 0.8395 and
# alpha = 3.06 deg, Euler, Roe, second order - a lambda shock on the upper surface that
# moves while the iterations run, from a uniform start. Not a validation case (no data for
# this section): what is checked is that the steady solver converges 6 orders from the
# free stream, and to the same forces on any rank count. The numerics are those of the
# AGARD stress case (cases/agard445/steady_alpha3_m096_coarse.yaml). Measured (session 24,
# scripts/bench-steady-wings.sh, 2 ranks): 6 orders in 38 iterations, 5.2-5.8 s, CL 0.28935
# (1 / 3 ranks: CN within 2e-8 / 1.6e-6); LU-SGS alone stalls near 2.4 orders (1500
# iterations, 36 s, CL 2.7 % low). Mesh: scripts/mesh.sh transonic_wing coarse (73 360 tets).
# Session 26: the Roe blocks analytically (preconditioner_flux_jacobian): 41 iterations,
# 5.34 / 5.37 s against 38, 5.85 / 5.77 s side by side, the same forces to 1e-6.
# The medium mesh: steady_medium.yaml, the same numerics (there the stall freezes the limiter)
# but the finite-difference blocks (the analytic ones: 75 iterations, no faster there).
case: transonic_wing_steady_coarse
mesh:
  file: mesh/transonic_wing_coarse.msh
freestream:
  mach: 0.8395
  pressure: 101325.0        # Pa (sea level: Euler flow depends on M and alpha only)
  temperature: 288.15       # K
  angle_of_attack_deg: 3.06
numerics:
  flux: roe
  order: 2
  limiter: venkatakrishnan
  # 10 first-order iterations and the CFL ramp over 15 (were 20 and 30): 0.72-0.82 of the
  # time, the same forces to 2e-5 (session 24, docs/performance.md)
  first_order_iterations: 10
  freeze_limiter_after_orders: 1.5
  # or sooner, after 5 iterations without a new low of the residual (a live limiter at the
  # shock holds the medium mesh's residual at 1.8 orders; here the drop comes first, the
  # same iterations bit for bit)
  freeze_limiter_after_stall_iterations: 5
  limiter_refreeze_tolerance: 0.005
  limiter_refreeze_every_iteration: true
  pseudo_time_solver: newton_krylov
  krylov_iterations: 20
  krylov_tolerance: 0.05
  krylov_operator: first_order
  preconditioner: block_ilu
  preconditioner_flux_jacobian: frozen_dissipation   # Roe's blocks analytically, |A| frozen (docs/performance.md, session 26)
  preconditioner_refresh_iterations: 10
  # the frozen phase accelerated (Anderson, 3 iterations kept): 37 iterations, 4.70 / 4.74 s
  # against 41, 5.13 / 5.13 s side by side, the same forces to 1e-6 (session 27)
  anderson_depth: 3
boundaries:
  wall: slip_wall
  symmetry: symmetry
  farfield: farfield
time:
  mode: steady
  cfl: 1000
  cfl_start: 2
  cfl_ramp_iterations: 15
  max_iterations: 300
  residual_drop_orders: 6
forces:
  marker: wall
  reference_point: [0.0, 0.0, 0.0]
  reference_area: 0.7530          # half-wing planform, m^2: semispan (root + tip chord) / 2
  reference_length: 0.8059        # root chord, m
output:
  directory: ../../results/transonic_wing_steady_coarse
  progress_every: 10
  checkpoint_every: 50
