# Steady flow about the rigid X-X missile at M = 2.5, 8 km (ISA), alpha = 2.07 deg, as
# the starting solution of the aeroelastic runs (Li & Ye 2019, section 4). Euler, AUSM+.
# Mesh: scripts/mesh.sh missile medium (the paper-size mesh, 399 462 cells). The settings
# are the coarse case's but for the freeze at 2.0 orders. Converges (session 20, 2 ranks,
# the mesh of fingerprint 6cead197c57609f1): 6.56 orders in 431 iterations (228 s beside
# other jobs; 1 rank: 428 iterations, 236 s, the same forces to 6 digits), CX 0.324559,
# CZ 0.602633, the live limiter's fixed point. Before session 20
# it stalled at 2.07 orders (CX 0.32834, CZ 0.60336): a base-corner cell emptied by the
# start could only double its pressure per update (limit_correction now lets a cell rise
# by 1e-3 of the free stream's), and the refreeze at converged states only (0.01) stalled
# at 4.2 orders after its first move; refrozen after every iteration (0.005), as the
# coarse case, it converges (docs/validation.md, docs/performance.md session 20).
case: missile_steady_medium
mesh:
  file: mesh/missile_medium.msh
freestream:
  mach: 2.5
  pressure: 35600.0        # Pa, ISA 8 km
  temperature: 236.15      # K
  angle_of_attack_deg: 2.07
numerics:
  flux: ausm_plus
  order: 2
  first_order_iterations: 200   # a robust start behind the blunt base
  freeze_limiter_after_orders: 2.0   # the limiter chatters below that; frozen, it converges
  # and then the limiter is refrozen (halfway to the factors of the current state) after
  # every Newton iteration until, at a converged state, no factor would move by 0.005: the
  # answer is then the live limiter's, whatever the partition or the moment of the freeze.
  limiter_refreeze_tolerance: 0.005
  limiter_refreeze_every_iteration: true
  limiter: venkatakrishnan
  venkatakrishnan_k: 5.0
  # LU-SGS through the start and while the limiter settles, Newton-Krylov once it is
  # frozen: the same converged flow as LU-SGS alone (CX to 2e-6) in 460 iterations
  # instead of 699, 12.5-17 s instead of 19.5-20 s on 2 ranks (scripts/bench-steady.sh;
  # frozen once); with the refreeze 488 iterations (9 checks), about a quarter more time.
  pseudo_time_solver: lu_sgs_then_newton_krylov
  krylov_iterations: 10
  krylov_tolerance: 0.05
  preconditioner: block_ilu
boundaries:
  wall: slip_wall          # wall_body, wall_head_fins, wall_tail_fins
  farfield: farfield
time:
  mode: steady
  cfl: 10                  # 20 diverged on one of the (non-reproducible) Gmsh meshes
  cfl_start: 1
  cfl_ramp_iterations: 200
  cfl_adaptation: residual   # the Newton iterations: from 10, x2 per falling residual
  cfl_max: 1000
  max_iterations: 2000
  residual_drop_orders: 6
forces:
  marker: wall
  reference_point: [0.0, 0.0, 0.0]   # nose tip
  reference_area: 0.0314159          # body cross-section pi D^2 / 4, m^2
  reference_length: 0.2              # body diameter D, m
output:
  directory: ../../results/missile_steady_medium
  progress_every: 50
  checkpoint_every: 500
