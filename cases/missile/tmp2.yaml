# The rigid missile spinning at 31.3 rad/s about its axis, unsteady (dual time, BDF2,
# the paper's step 2e-4 s), starting from the converged steady flow:
#   run cases/missile/steady_coarse.yaml first (it writes the checkpoint used here).
case: tmp
mesh:
  file: mesh/missile_coarse.msh
restart:
  file: ../../results/missile_steady_coarse/missile_steady_coarse_checkpoint.h5
freestream:
  mach: 2.5
  pressure: 35600.0
  temperature: 236.15
  angle_of_attack_deg: 2.07
numerics:
  flux: ausm_plus
  order: 2
  limiter: venkatakrishnan
  # Sub-iterations: Newton steps, each solved by GMRES (at most 10 iterations, 0.05 drop)
  # preconditioned by 3 symmetric Gauss-Seidel sweeps; the limiter is frozen within a
  # step. 3 Newton steps (32 residual evaluations, 1.7 s on 2 ranks) give 3.3-3.6
  # orders at this step; LU-SGS alone (pseudo_time_solver: lu_sgs, cfl: 20) needs about
  # 50 iterations for 3 orders, in about the same time (scripts/bench-flow.sh).
  pseudo_time_solver: newton_krylov
  krylov_iterations: 30
  preconditioner: block_ilu
  krylov_tolerance: 0.001
  preconditioner_sweeps: 3
boundaries:
  wall: slip_wall
  farfield: farfield
time:
  mode: unsteady
  time_step: 2.0e-4          # s (0.36 deg of roll per step)
  steps: 1
  cfl: 1000
  max_subiterations: 20
  subiteration_drop_orders: 3
motion:
  type: spin
  spin_rate: 31.3            # rad/s about the body x axis
  centre_of_mass: [2.37, 0.0, 0.0]
forces:
  marker: wall
  reference_point: [0.0, 0.0, 0.0]
  reference_area: 0.0314159
  reference_length: 0.2
output:
  directory: ../../results/missile_spin_coarse
  progress_every: 1
  checkpoint_every: 0
