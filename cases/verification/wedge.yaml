# Supersonic 10-degree wedge, M = 2.5 (exact: shock angle 31.85 deg, p2/p1 = 1.8639).
# Mesh: scripts/mesh.sh wedge 1
case: wedge
mesh:
  file: mesh/wedge_1.msh
freestream:
  mach: 2.5
  pressure: 100000.0     # Pa
  temperature: 300.0     # K
numerics:
  flux: roe
  order: 2
  limiter: venkatakrishnan
boundaries:
  wall: slip_wall
  inflow: supersonic_inflow
  top: farfield
  outflow: supersonic_outflow
  symmetry: symmetry
time:
  mode: steady
  cfl: 50
  cfl_start: 2
  cfl_ramp_iterations: 100
  max_iterations: 1000
  residual_drop_orders: 8
forces:
  marker: wall
  reference_area: 0.05
  reference_length: 1.0
output:
  directory: ../../results/wedge
  progress_every: 25
