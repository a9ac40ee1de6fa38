# The flexible X-X missile spinning at 31.3 rad/s, coupled (Li & Ye 2019, section 4):
# M 2.5, 8 km, alpha 2.07 deg, AUSM+, 8 elastic modes (cases/missile/structure.yaml),
# eta_1(0) = 1 (the paper's start: a nose deflection of 0.118 m on this model), dt 2e-4 s,
# 5000 steps = 1 s of flight.
#   run cases/missile/steady_coarse.yaml first (its checkpoint is the start here)
# The spin starts impulsively from the steady flow at t = 0 (the same in the no-spin case,
# at rate 0); the structure moves from the first step.
case: missile_aeroelastic_spin_coarse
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
  pseudo_time_solver: newton_krylov   # see spin_coarse.yaml
  krylov_iterations: 8
  krylov_tolerance: 0.03
  preconditioner: block_ilu
  preconditioner_refresh: physical_step   # factors built once per step: the same step, less time
  preconditioner_refresh_steps: 5     # and kept for 5 steps: 10 % less time (docs/performance.md)
  # The ILU eliminates the cells downstream (at M 2.5 the first-order Jacobian is then
  # nearly triangular): 20-22 residual evaluations per step instead of 28, Q within 2e-5
  # of converged steps (scripts/bench-step.sh; docs/performance.md).
  ilu_ordering: streamwise
  # From 3 U^n - 3 U^(n-1) + U^(n-2) (the limiter of U^n), the limiter relaxed half way
  # from the previous step's: the live one alternates between steps in the fins' shock
  # cells, and that was most of each step's start residual. Steps 11-360 from the steady
  # flow 12.6 residual evaluations instead of 16.4 (no spin 11.6 instead of 14.7), steps
  # 301-360 10.5 instead of 15.1 with Q 6.6 times closer to converged steps; the relaxed
  # limiter moves Q by at most 3e-4 of its largest after step 20 (1.9e-3 in step 2 of the
  # impulsive start), within the time step's own error (docs/performance.md, session 28;
  # the results in docs/validation.md were made with the live limiter and the linear start).
  subiteration_start: extrapolated_quadratic
  limiter_step_relaxation: 0.5
boundaries:
  wall: slip_wall
  farfield: farfield
time:
  mode: unsteady
  time_step: 2.0e-4          # s
  steps: 5000
  cfl: 1000
  max_subiterations: 20
  subiteration_drop_orders: 3.5     # (3 Newton steps; 2 leave a Q error that grows by steps)
motion:
  type: spin                 # the one rigid motion: the mesh and the spinning-body terms
  spin_rate: 31.3            # rad/s about the body x axis, through the structure's centre of mass
structure:
  file: structure.yaml
aeroelastic:
  # Or 2 Newton steps once Q changes by at most 1e-4 and the residual is 2.75 orders down
  # (mid-run 15 residual evaluations per step instead of 21, Q and CX within 7e-5 of
  # converged steps; without the 2.75 the axial force strayed 2e-4: docs/performance.md).
  force_tolerance: 1.0e-4
  force_stop_min_drop_orders: 2.75
  initial_displacement: [1, 0, 0, 0, 0, 0, 0, 0]   # eta_1(0) = 1, all eta'(0) = 0
  mesh_motion:
    basis: wendland_c2
    support_radius: 2.4      # m, half the wall's extent: the body bends as a whole
    tolerance: 1.0e-3
forces:
  marker: wall
  reference_point: [0.0, 0.0, 0.0]
  reference_area: 0.0314159
  reference_length: 0.2
output:
  directory: ../../results/missile_aeroelastic_spin_coarse
  progress_every: 10
  checkpoint_every: 250
  fields_every: 50
