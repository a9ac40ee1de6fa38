# Steady flow about the rigid AGARD 445.6 wing at M = 0.901, alpha = 0 (the flutter
# point of AGARD R-765: p from rho = 0.0995 kg/m^3 and T of the test), Euler, Roe.
# The lift must vanish by symmetry of the section. Mesh: scripts/mesh.sh agard445 coarse
case: agard445_steady_coarse
mesh:
  file: mesh/agard445_coarse.msh
freestream:
  mach: 0.901
  pressure: 7704.0          # Pa: rho = 0.0995 kg/m^3 at T = 269.8 K (V = 296.7 m/s at M 0.901)
  temperature: 269.8        # K
  angle_of_attack_deg: 0.0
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
  # LU-SGS alone stalls near 2.2 orders here (the transonic shock on the upper surface
  # keeps moving); implicit steps solved by GMRES (20 iterations, preconditioned by the
  # block ILU(0) factors of the first-order Roe Jacobian) converge 6 orders: on that
  # assembled Jacobian (krylov_operator: first_order) in 54 steps, 14.3 s on 2 ranks;
  # matrix-free Newton steps take 45, 18.8 s (docs/performance.md, session 12).
  pseudo_time_solver: newton_krylov
  krylov_iterations: 20
  krylov_tolerance: 0.05
  krylov_operator: first_order
  preconditioner: block_ilu
  # the factors kept up to 10 steps once the ramp has ended, while the residual falls:
  # 54 iterations in 9.85 s instead of 11.4 s on 2 ranks, the forces the same to 5e-8
  # (session 23, docs/performance.md)
  preconditioner_refresh_iterations: 10
  # the frozen phase accelerated (Anderson, 3 iterations kept): 31 iterations, 6.66 / 6.58 s
  # against 43, 8.34 / 8.15 s side by side, the same forces to 1e-6; the coarse flutter
  # search restarted from it gives the same points (V_f* 0.34454; session 27)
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
  directory: ../../results/agard445_steady_coarse
  progress_every: 10
  checkpoint_every: 50
