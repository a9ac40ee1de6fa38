# A transonic stress case for the steady solvers (robustness issue): the rigid AGARD 445.6
# wing at M = 0.96 and alpha = 3 deg, Euler, Roe, second order - a strong shock on the
# upper surface that moves while the iterations run. Not a validation case (no data):
# what is checked is that the solver either converges to a physical flow or stops
# saying why, never reporting forces of a state with vacuum or absurd Mach cells.
# Same free-stream density and temperature as the flutter point. Session 26: the Roe
# blocks analytically (preconditioner_flux_jacobian): 64 iterations, 8.74 / 8.85 s against
# 63, 9.84 / 10.04 s side by side (0.88), the same forces to 1e-6.
case: agard445_alpha3_m096_coarse
mesh:
  file: mesh/agard445_coarse.msh
freestream:
  mach: 0.96
  pressure: 7704.0          # Pa (rho = 0.0995 kg/m^3 at T = 269.8 K)
  temperature: 269.8        # K
  angle_of_attack_deg: 3.0
numerics:
  flux: roe
  order: 2
  limiter: venkatakrishnan
  # 10 first-order iterations and the CFL ramp over 15 (were 20 and 30): 0.72-0.82 of the
  # time, the same forces to 2e-5 (session 24, docs/performance.md)
  first_order_iterations: 10
  freeze_limiter_after_orders: 1.5
  # then refrozen halfway to the limiter of the current state after every Newton
  # iteration until a converged state's limiter moves no factor by 0.005: the live
  # limiter's answer, not that of the moment of the freeze (session 16: the same
  # iterations within 2; the stress case's CL 6e-8 apart on 1 and 2 ranks instead of 4e-7)
  limiter_refreeze_tolerance: 0.005
  limiter_refreeze_every_iteration: true
  pseudo_time_solver: newton_krylov
  krylov_iterations: 20
  krylov_tolerance: 0.05
  krylov_operator: first_order    # 72 steps, 18-20 s on 2 ranks; matrix-free 54, 24.5 s
  preconditioner: block_ilu
  preconditioner_flux_jacobian: frozen_dissipation   # Roe's blocks analytically, |A| frozen (docs/performance.md, session 26)
  # the factors kept up to 10 steps once the ramp has ended, while the residual falls:
  # 73 iterations in 11.78 s instead of 74 in 14.03 s on 2 ranks, the forces the same to 5e-8
  # (session 23, docs/performance.md)
  preconditioner_refresh_iterations: 10
  # the frozen phase accelerated (Anderson, 3 iterations kept): 44 iterations, 6.40 / 6.48 s
  # against 64, 8.49 / 8.62 s side by side, the same forces to 1e-6 (session 27)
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
  reference_area: 0.353149        # half-wing planform, m^2
  reference_length: 0.5587        # root chord, m
output:
  directory: ../../results/agard445_alpha3_m096_coarse
  progress_every: 10
  checkpoint_every: 50
