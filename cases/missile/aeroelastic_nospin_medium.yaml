# The flexible X-X missile without spin, coupled (Li & Ye 2019, section 4):
# M 2.5, 8 km, alpha 2.07 deg, AUSM+, 8 elastic modes (cases/missile/structure.yaml),
# eta_1(0) = 1 (the paper's start: a nose deflection of 0.118 m on this model), dt 2e-4 s,
# 5000 steps = 1 s of flight.
#   run cases/missile/steady_medium.yaml first (its checkpoint is the start here)
# The spin starts impulsively from the steady flow at t = 0 (the same in the no-spin case,
# at rate 0); the structure moves from the first step.
# The paper-size mesh, for clusters (scripts/cluster/missile_coupled.slurm). Sub-iterations:
# the impulsive start (the steady flow on the mesh bent to eta_1 = 1) stalls Newton-Krylov
# on this mesh (0.6-2.0 of the 3 orders in 20 Newton steps, 56-109 s per step, and the flow
# diverges by step 8), so the first 100 steps take LU-SGS (80 iterations at CFL 20: about
# 3 orders in 63-77, 7.5-9 s per step on 2 ranks, quiet; time.start keeps their stop and
# start as they were); from step 101 on Newton-Krylov with the coarse mesh's settings
# (the streamwise ILU, the extrapolated start, 3.5 orders or Q within 1e-4 once 2.75):
# spinning steps 201-210 in 23.9 residual evaluations per step instead of 55.9 (4.8
# instead of 9.9 s), Q within 5.7e-6 of steps converged 6 orders (5.5e-6 before), and
# through the spinning run's stall phase (steps 231-250) 105 instead of 152 evaluations
# per step (docs/performance.md, session 17); since session 21 (a cell's CFL number cut
# where its Newton correction is bounded, numerics.bounded_cell_cfl_factor's default) the
# spinning steps 229-260 take 34.5 instead of 123 evaluations per step (this no-spin run
# still stalls from step 187: a near-vacuum cell behind the base whose step seems to have no
# positive-pressure solution, docs/performance.md, session 22). LU-SGS's 3 orders
# leave Q 0.4-1.1e-4 off (measured from the step-100 state, docs/validation.md).
case: missile_aeroelastic_nospin_medium
mesh:
  file: mesh/missile_medium.msh
restart:
  file: ../../results/missile_steady_medium/missile_steady_medium_checkpoint.h5
freestream:
  mach: 2.5
  pressure: 35600.0
  temperature: 236.15
  angle_of_attack_deg: 2.07
numerics:
  flux: ausm_plus
  order: 2
  limiter: venkatakrishnan
  pseudo_time_solver: newton_krylov   # after time.start's steps; see spin_coarse.yaml
  krylov_iterations: 8
  krylov_tolerance: 0.03
  preconditioner: block_ilu
  preconditioner_refresh: physical_step   # factors built once per step: the same step, less time
  ilu_ordering: streamwise            # the ILU eliminates the cells downstream (see the coarse case)
  subiteration_start: extrapolated    # from 2 U^n - U^(n-1), the limiter of U^n
boundaries:
  wall: slip_wall
  farfield: farfield
time:
  mode: unsteady
  time_step: 2.0e-4          # s
  steps: 5000
  cfl: 1000
  max_subiterations: 20
  subiteration_drop_orders: 3.5
  start:                     # steps 1-100: LU-SGS through the impulsive start
    steps: 100
    pseudo_time_solver: lu_sgs
    cfl: 20
    max_subiterations: 80
    subiteration_drop_orders: 3        # (and no stop on Q in these steps)
    subiteration_start: previous_step
motion:
  type: spin                 # the same rigid motion as aeroelastic_spin_coarse.yaml, at rate 0
  spin_rate: 0.0
structure:
  file: structure.yaml
aeroelastic:
  # After the start: or 2 Newton steps once Q changes by at most 1e-4 and the residual is
  # 2.75 orders down (as on the coarse mesh).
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
  directory: ../../results/missile_aeroelastic_nospin_medium
  progress_every: 10
  checkpoint_every: 100       # 11-14 s per step here: a restart loses at most 25 min
  fields_every: 250           # 39 MB each
