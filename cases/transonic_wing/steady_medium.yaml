# The lambda-shock stress wing on the medium mesh (scripts/mesh.sh transonic_wing medium:
# 315 952 tets, about the size of issue 12's held-out wing, 332 k): the coarse case file
# (steady_coarse.yaml, whose header says what the case is), the same numerics but the
# flux blocks by finite differences: preconditioner_flux_jacobian: frozen_dissipation took
# 75 iterations instead of 71 here, 45.0-48.5 s against 45.8-48.2 s side by side (session 26).
case: transonic_wing_steady_medium
mesh:
  file: mesh/transonic_wing_medium.msh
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
  # frozen at 1.5 orders alone, the live limiter at the shock near the tip holds the
  # residual at 1.8 orders (300 iterations, 148 s): the stall freezes it, after 5 iterations
  # without a new low (iteration 17), then 6 orders in 71 iterations, 44.9-48.8 s on 2 ranks
  # (after 10: iteration 31, 78 iterations, 48.1-51.0 s side by side; 1 rank: 66
  # iterations, CL within 1.9e-6; session 25, docs/performance.md)
  freeze_limiter_after_orders: 1.5
  freeze_limiter_after_stall_iterations: 5
  limiter_refreeze_tolerance: 0.005
  limiter_refreeze_every_iteration: true
  pseudo_time_solver: newton_krylov
  krylov_iterations: 20
  krylov_tolerance: 0.05
  krylov_operator: first_order
  preconditioner: block_ilu
  preconditioner_refresh_iterations: 10
  # the frozen phase accelerated (Anderson, 3 iterations kept, the state and the limiter):
  # 58 iterations, 35.1 / 36.2 s against 71, 44.2 / 45.6 s side by side, CL the same to
  # 1e-6 (session 27, docs/performance.md)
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
  directory: ../../results/transonic_wing_steady_medium
  progress_every: 10
  checkpoint_every: 50
