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
# 3 orders in 63-77, 7.5-9 s per step on 2 ranks, quiet); from step 101 on Newton-Krylov as
# on the coarse mesh: 3 orders in 4-6 Newton steps (37-55 residual evaluations, 11-14 s per
# step) with Q within 0.5-2.7e-5 of a 5-order solution, where LU-SGS's 3 orders leave it
# 0.4-1.1e-4 off (measured from the step-100 state, docs/validation.md): accuracy bought
# for 40 % more time per step; about 17 h per second of flight on 2 cores.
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
boundaries:
  wall: slip_wall
  farfield: farfield
time:
  mode: unsteady
  time_step: 2.0e-4          # s
  steps: 5000
  cfl: 1000
  max_subiterations: 20
  subiteration_drop_orders: 3
  start:                     # steps 1-100: LU-SGS through the impulsive start
    steps: 100
    pseudo_time_solver: lu_sgs
    cfl: 20
    max_subiterations: 80
motion:
  type: spin                 # the same rigid motion as aeroelastic_spin_coarse.yaml, at rate 0
  spin_rate: 0.0
structure:
  file: structure.yaml
aeroelastic:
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
