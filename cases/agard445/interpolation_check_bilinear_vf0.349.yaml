# The second point of the mode-shape interpolation check (interpolation_check_bilinear.yaml,
# whose V_f = 0.34437 gave zeta +0.00298 with the bilinear shapes): V_f = 0.349, where the
# damping slope of the coarse search (-0.66 per unit V_f) puts the bilinear shapes' neutral
# point (0.34437 + 0.00298 / 0.66). The two points bracket or locate it by themselves.
#   run cases/agard445/steady_coarse.yaml first (the same steady flow, rescaled)
# Start: the steady flow and a modal velocity eta'_1(0) = 0.05 1/s, as flutter_coarse.yaml.
case: agard445_bilinear_vf0.349
mesh:
  file: mesh/agard445_coarse.msh
restart:
  file: ../../results/agard445_steady_coarse/agard445_steady_coarse_checkpoint.h5
flutter:
  mach: 0.901
  speed_index: 0.349
  mass_ratio: 143.92
  wing_mass: 1.866668         # kg: rho mu V_cone, the experiment's rho = 0.0995 kg/m^3 at mu = 143.92
  root_chord: 0.5587          # m; the root semichord b_s = 0.27935 m
  tip_chord: 0.3682           # m
  semispan: 0.762             # m
  torsion_frequency: 239.3    # rad/s, omega_alpha: the README's value, which reproduces the
                              # published speed indices (the torsion mode's 38.165 Hz is
                              # 239.80 rad/s: 0.2 % more in V_f); used for omega_f/omega_alpha too
numerics:
  flux: roe
  order: 2
  limiter: venkatakrishnan
  pseudo_time_solver: newton_krylov
  krylov_iterations: 10
  krylov_tolerance: 0.03
  preconditioner: block_ilu
boundaries:
  wall: slip_wall
  symmetry: symmetry
  farfield: farfield
time:
  mode: unsteady
  time_step: 2.7310e-4        # s, T_4 / 40
  steps: 640                  # 0.175 s: 2.8 periods of the flutter mode (about 16 Hz)
  cfl: 1000
  max_subiterations: 20
  subiteration_drop_orders: 3
structure:
  file: structure_bilinear.yaml
aeroelastic:
  initial_velocity: [0.05, 0, 0, 0]
  mesh_motion:
    support_radius: 0.8       # m: the wing's extent
    static_markers: [farfield]
    sliding_markers: [symmetry]   # the root plane: nodes slide in it
forces:
  marker: wall
  reference_point: [0.0, 0.0, 0.0]
  reference_area: 0.353149
  reference_length: 0.5587
output:
  directory: ../../results/agard445_interpolation_check
  progress_every: 20
  checkpoint_every: 100
  fields_every: 40
