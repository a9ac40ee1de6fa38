# Steady flow about the rigid X-X missile at M = 2.5, 8 km (ISA), alpha = 2.07 deg, as
# the starting solution of the aeroelastic runs (Li & Ye 2019, section 4). Euler, AUSM+.
# Mesh: scripts/mesh.sh missile medium (the paper-size mesh, 399 462 cells). The settings
# are the coarse case's but for the freeze. NOT converging (session 9, 2 ranks, the mesh
# of fingerprint 6cead197c57609f1): with a freeze at 2.5
# orders the LU-SGS stalls 2.4 orders below the first second-order residual (CX 0.32543
# after 1050 iterations), the freeze never comes and Newton never starts; with the freeze
# at 2.0 (here) Newton-Krylov at CFL 1000 stalls at 2.07 orders (CX 0.32834, CZ 0.60336,
# settled to 1e-5 by iteration 500; CX 0.9 % above the live limiter's stalled value). Session
# 8's medium flow (scripts/bench-coupling.sh, the coarse settings of then) converged 6
# orders in 1079 iterations (CX 0.3247); its mesh's fingerprint was not recorded. The
# coupled medium runs start from this flow (593 iterations); the impulsive start from
# eta_1 = 1 outweighs the 0.1 % in CZ. A robust steady start is issue 12's (part 2).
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
  # and once converged, the limiter is refrozen at the solution (halfway to its new factors)
  # until no factor moves by 0.01: the answer is then the live limiter's, whatever the
  # partition or the moment of the freeze (frozen once: CX 5e-5 off, 1e-5 between 1 and 2
  # ranks; refrozen: CX within about 1e-6)
  limiter_refreeze_tolerance: 0.01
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
