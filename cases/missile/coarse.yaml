# Default small case of the demo: the coarse missile mesh (scripts/mesh.sh missile coarse).
case: missile_coarse
mesh:
  file: mesh/missile_coarse.msh
output:
  directory: ../../results/missile_coarse
