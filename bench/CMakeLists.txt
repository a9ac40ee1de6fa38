# Benchmarks (not tests): scripts/bench-mesh.sh runs them and prints the figures.
add_executable(bench_mesh bench_mesh.cpp)
target_link_libraries(bench_mesh PRIVATE spinflex_partition)
add_executable(bench_motion bench_motion.cpp)
target_link_libraries(bench_motion PRIVATE spinflex_motion spinflex_structure)
add_executable(bench_flow bench_flow.cpp)
target_link_libraries(bench_flow PRIVATE spinflex_flow)
add_executable(bench_partition bench_partition.cpp)
target_link_libraries(bench_partition PRIVATE spinflex_partition)
