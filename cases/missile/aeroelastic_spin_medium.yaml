# The flexible X-X missile spinning at 31.3 rad/s, coupled (Li & Ye 2019, section 4):
# M 2.5, 8 km, alpha 2.07 deg, AUSM+, 8 elastic modes (cases/missile/structure.yaml),
# eta_1(0) = 1 (the paper's start: a nose deflection of 0.118 m on this model), dt 2e-4 s,
# 5000 steps = 1 s of flight.
#   run cases/missile/steady_medium.yaml first (its checkpoint is the start here)
# The spin starts impulsively from the steady flow at t = 0 (the same in the no-spin case,
# at rate 0); the structure moves from the first step.
# The paper-size mesh, for clusters (scripts/cluster/missile_coupled.slurm). Sub-iterations:
# LU-SGS, not the coarse cases' Newton-Krylov: on this mesh the impulsive start (the steady
# flow on the mesh bent to eta_1 = 1) stalls Newton-Krylov (0.6-2.0 of the 3 orders in 20
# Newton steps, 56-109 s per step) and the flow diverges by step 8; 80 LU-SGS iterations
# at CFL 20 give 2.55-2.85 orders per step, rising, at 13.5 s per step on 2 ranks (about
# 19 h per second of flight; docs/validation.md). The same eta_1 as Newton-Krylov to 1e-5.
case: missile_aeroelastic_spin_medium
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
  pseudo_time_solver: lu_sgs
boundaries:
  wall: slip_wall
  farfield: farfield
time:
  mode: unsteady
  time_step: 2.0e-4          # s
  steps: 5000
  cfl: 20
  max_subiterations: 80
  subiteration_drop_orders: 3
motion:
  type: spin                 # the one rigid motion: the mesh and the spinning-body terms
  spin_rate: 31.3            # rad/s about the body x axis, through the structure's centre of mass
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
  directory: ../../results/missile_aeroelastic_spin_medium
  progress_every: 10
  checkpoint_every: 100       # 13.5 s per step here: a restart loses at most 23 min
  fields_every: 250           # 39 MB each
