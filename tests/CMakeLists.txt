# Test suite (ctest). MPI tests run on 1 and 2 ranks; the generated meshes come from
# the generate_test_meshes fixture, which runs gmsh on the project's .geo scripts.
set(SPINFLEX_TEST_MESHES ${CMAKE_BINARY_DIR}/test-meshes)
set(SPINFLEX_TEST_OUTPUT ${CMAKE_BINARY_DIR}/test-output)
set(test_environment SPINFLEX_TEST_MESHES=${SPINFLEX_TEST_MESHES} SPINFLEX_TEST_OUTPUT=${SPINFLEX_TEST_OUTPUT}
    OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1)
set(mpirun ${MPIEXEC_EXECUTABLE} --oversubscribe --allow-run-as-root)

add_test(NAME generate_test_meshes
         COMMAND ${CMAKE_SOURCE_DIR}/scripts/generate-test-meshes.sh ${SPINFLEX_TEST_MESHES})
set_tests_properties(generate_test_meshes PROPERTIES FIXTURES_SETUP meshes TIMEOUT 300)

add_executable(spinflex_tests test_mesh_readers.cpp test_mesh_errors.cpp test_case_meshes.cpp
  test_beam_model.cpp test_spinning_equations.cpp test_hlm_integrator.cpp test_modal_models.cpp
  test_fluxes.cpp test_rigid_motion.cpp test_gmres.cpp test_anderson.cpp test_step_start.cpp test_flutter_freestream.cpp test_matrix_pencil.cpp
  test_flutter_search.cpp test_cfl_control.cpp test_gradients.cpp test_process_memory.cpp)
target_link_libraries(spinflex_tests PRIVATE spinflex_structure spinflex_flow spinflex_motion spinflex_analysis
  spinflex_huge_pages GTest::gtest_main)
target_compile_definitions(spinflex_tests PRIVATE SPINFLEX_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_test(NAME unit COMMAND spinflex_tests)
set_tests_properties(unit PROPERTIES FIXTURES_REQUIRED meshes ENVIRONMENT "${test_environment}" TIMEOUT 600)

add_executable(spinflex_mpi_tests mpi_main.cpp test_parallel.cpp test_mesh_motion.cpp test_flow_solver.cpp
  test_coupling.cpp)
target_link_libraries(spinflex_mpi_tests PRIVATE spinflex_coupling GTest::gtest)
target_compile_definitions(spinflex_mpi_tests PRIVATE SPINFLEX_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
add_test(NAME mpi_1rank COMMAND ${mpirun} -np 1 $<TARGET_FILE:spinflex_mpi_tests>)
set_tests_properties(mpi_1rank PROPERTIES FIXTURES_REQUIRED meshes FIXTURES_SETUP serial_output
                     ENVIRONMENT "${test_environment}" TIMEOUT 600)
add_test(NAME mpi_2ranks COMMAND ${mpirun} -np 2 $<TARGET_FILE:spinflex_mpi_tests>)
set_tests_properties(mpi_2ranks PROPERTIES FIXTURES_REQUIRED "meshes;serial_output"
                     ENVIRONMENT "${test_environment}" TIMEOUT 600)

# The command line: help, bad input, the main job on 2 ranks (on the fly and from a
# partition file).
add_test(NAME cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:spinflex>
         ${SPINFLEX_TEST_MESHES} ${SPINFLEX_TEST_OUTPUT}/cli)
set_tests_properties(cli PROPERTIES FIXTURES_REQUIRED meshes ENVIRONMENT "${test_environment}" TIMEOUT 900)

# The figure script's spectrum and peak tool on synthetic signals (its run on real
# outputs is in the cli test).
add_test(NAME figures COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_figures.py
                              $<TARGET_FILE:spinflex>)
set_tests_properties(figures PROPERTIES TIMEOUT 120)
