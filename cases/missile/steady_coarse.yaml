# Steady flow about the rigid X-X missile at M = 2.5, 8 km (ISA), alpha = 2.07 deg, as
# the starting solution of the aeroelastic runs (Li & Ye 2019, section 4). Euler, AUSM+.
# Mesh: scripts/mesh.sh missile coarse
case: missile_steady_coarse
mesh:
  file: mesh/missile_coarse.msh
freestream:
  mach: 2.5
  pressure: 35600.0        # Pa, ISA 8 km
  temperature: 236.15      # K
  angle_of_attack_deg: 2.07
numerics:
  flux: ausm_plus
  order: 2
  first_order_iterations: 200   # a robust start behind the blunt base
  freeze_limiter_after_orders: 1.5   # the limiter chatters below that; frozen, it converges
  # and then the limiter is refrozen (halfway to the factors of the current state) after
  # every Newton iteration until, at a converged state, no factor would move by 0.005: the
  # answer is then the live limiter's, whatever the partition or the moment of the freeze
  # (CX within 1.8e-6, CZ 4.2e-7 on 1, 2 and 3 ranks; frozen once: CX 5e-5 off).
  limiter_refreeze_tolerance: 0.005
  limiter_refreeze_every_iteration: true
  limiter: venkatakrishnan
  venkatakrishnan_k: 5.0
  # LU-SGS through the start and while the limiter settles, then, once it is frozen, an
  # implicit solve per iteration on the assembled first-order Jacobian (a defect
  # correction, as SU2's implicit Euler) at an adaptive CFL up to 100, its block ILU kept
  # for up to 10 iterations while the CFL stays and the residual falls: the same converged
  # flow as LU-SGS alone in 293 iterations instead of 691, 0.476 of its time on 2 ranks
  # (scripts/bench-steady.sh; docs/performance.md, session 23). Not robust beyond that:
  # cfl_max 200 diverged, a freeze at 1.0 orders too; the medium mesh needs the freeze at
  # 2.0 (steady_medium.yaml). Before (sessions 16-22): frozen at 2.5 orders, matrix-free
  # Newton up to CFL 1000, 466 iterations, 0.67-0.72 of LU-SGS alone.
  pseudo_time_solver: lu_sgs_then_newton_krylov
  krylov_operator: first_order
  krylov_iterations: 10
  krylov_tolerance: 0.05
  preconditioner: block_ilu
  preconditioner_refresh_iterations: 10
boundaries:
  wall: slip_wall          # wall_body, wall_head_fins, wall_tail_fins
  farfield: farfield
time:
  mode: steady
  cfl: 10                  # 20 diverged on one of the (non-reproducible) Gmsh meshes
  cfl_start: 1
  cfl_ramp_iterations: 200
  cfl_adaptation: residual   # the Newton iterations: from 10, x2 per falling residual
  cfl_max: 100               # 200 diverged (the defect correction, not Newton's method)
  cfl_stall_iterations: 3    # a residual creeping up 3 iterations in a row cuts the CFL
  max_iterations: 2000
  residual_drop_orders: 6
forces:
  marker: wall
  reference_point: [0.0, 0.0, 0.0]   # nose tip
  reference_area: 0.0314159          # body cross-section pi D^2 / 4, m^2
  reference_length: 0.2              # body diameter D, m
output:
  directory: ../../results/missile_steady_coarse
  progress_every: 50
  checkpoint_every: 500
