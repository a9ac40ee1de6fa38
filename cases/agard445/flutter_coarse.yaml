# AGARD 445.6 weakened wing, coupled, at a flutter point of the similarity parameters
# (Li & Ye 2019, section 3; cases/agard445/README.md): M 0.901, mass ratio 143.92, speed
# index V_f (0.342 here: the paper's flutter point; `spinflex flutter` varies it), Euler,
# Roe, second order, the four measured modes, dt = T_4 / 40 (T_4 = 1 / 91.5448 Hz).
#   run cases/agard445/steady_coarse.yaml first: its flow, of the same Mach number, is
#   rescaled to each speed index (at fixed M and mu only V, p and T change)
# Start: the steady flow and a modal velocity eta'_1(0) = 0.05 1/s: mode 1 then swings by
# about 0.05 / 60.3 rad/s = 8e-4 (0.6 mm at the tip, whose mode-1 shape is 0.73 m per unit
# eta): small enough for the linear response whose damping decides flutter.
case: agard445_flutter_coarse
mesh:
  file: mesh/agard445_coarse.msh
restart:
  file: ../../results/agard445_steady_coarse/agard445_steady_coarse_checkpoint.h5
flutter:
  mach: 0.901
  speed_index: 0.342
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
  krylov_tolerance: 0.1
  # Implicit steps on the assembled first-order Jacobian (a defect correction of the
  # second-order residual): 3 orders leave Q within 5.5e-5 of converged steps, for 10.2
  # LU-SGS iterations' time per step against matrix-free Newton's 20.3 at the 3.5 orders
  # it needs (scripts/bench-step.sh --wing; docs/performance.md).
  krylov_operator: first_order
  preconditioner: block_ilu
  preconditioner_refresh: physical_step   # the Jacobian built once per step (here harmless)
  preconditioner_refresh_steps: 10    # and kept for 10 steps, rebuilt when it has gone stale
  # From 3 U^n - 3 U^(n-1) + U^(n-2), the limiter of U^n (the same equations): steps 11-100
  # 3.8 residual evaluations instead of 5.2, 0.70 of the time, Q as close to converged
  # steps (docs/performance.md, session 28). The live limiter is kept: relaxed between steps
  # (the missile's limiter_step_relaxation) it gained 0.65 but moved Q by 1.2e-4.
  subiteration_start: extrapolated_quadratic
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
  file: structure.yaml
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
  directory: ../../results/agard445_flutter_coarse
  progress_every: 20
  checkpoint_every: 100
  fields_every: 40
