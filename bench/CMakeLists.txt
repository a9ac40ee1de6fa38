# Benchmarks (not tests): scripts/bench-mesh.sh runs them and prints the figures. Each links
# the huge-page allocation of the spinflex executable, so that it measures what a run does.
add_executable(bench_mesh bench_mesh.cpp)
target_link_libraries(bench_mesh PRIVATE spinflex_partition spinflex_huge_pages)
add_executable(bench_motion bench_motion.cpp)
target_link_libraries(bench_motion PRIVATE spinflex_motion spinflex_structure spinflex_huge_pages)
add_executable(bench_flow bench_flow.cpp)
target_link_libraries(bench_flow PRIVATE spinflex_flow spinflex_huge_pages)
add_executable(bench_partition bench_partition.cpp)
target_link_libraries(bench_partition PRIVATE spinflex_partition spinflex_huge_pages)
add_executable(bench_kernels bench_kernels.cpp)
target_link_libraries(bench_kernels PRIVATE spinflex_flow spinflex_partition spinflex_huge_pages)
