cmake_minimum_required(VERSION 3.20)
project(spinflex VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
add_compile_options(-Wall -Wextra)


# Every dependency names the Debian package that provides it when it is missing.
function(spinflex_require found what package)
  if(NOT ${found})
    message(FATAL_ERROR "spinflex: ${what} not found. Install it with: apt-get install ${package} "
                        "(or run ./scripts/install-deps.sh)")
  endif()
endfunction()

find_package(Eigen3 3.3 QUIET NO_MODULE)
spinflex_require(Eigen3_FOUND "Eigen3" libeigen3-dev)
find_package(MPI QUIET COMPONENTS C CXX)
spinflex_require(MPI_FOUND "MPI (Open MPI)" "openmpi-bin libopenmpi-dev")
find_package(PkgConfig QUIET)
spinflex_require(PKG_CONFIG_FOUND "pkg-config" pkg-config)
pkg_check_modules(HDF5MPI QUIET IMPORTED_TARGET hdf5-openmpi)
spinflex_require(HDF5MPI_FOUND "parallel HDF5 (hdf5-openmpi)" libhdf5-openmpi-dev)
find_path(METIS_INCLUDE_DIR metis.h)
find_library(METIS_LIBRARY metis)
if(METIS_INCLUDE_DIR AND METIS_LIBRARY)
  set(METIS_FOUND TRUE)
endif()
spinflex_require(METIS_FOUND "METIS" libmetis-dev)
find_package(yaml-cpp QUIET)
spinflex_require(yaml-cpp_FOUND "yaml-cpp" libyaml-cpp-dev)
find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp)
if(CLI11_INCLUDE_DIR)
  set(CLI11_FOUND TRUE)
endif()
spinflex_require(CLI11_FOUND "CLI11" libcli11-dev)
find_package(GTest QUIET)
spinflex_require(GTest_FOUND "GoogleTest" "libgtest-dev googletest")

# --- libraries, in dependency order: core -> mesh -> parallel/partition -> io -> flow, motion,
# structure -> coupling -> the spinflex executable (app)
# The version and git commit, regenerated at every build (cmake/version.cmake).
set(SPINFLEX_VERSION_SOURCE ${CMAKE_BINARY_DIR}/generated/version.cpp)
add_custom_target(spinflex_version_source
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${SPINFLEX_VERSION_SOURCE}
          -DVERSION=${PROJECT_VERSION} -P ${CMAKE_SOURCE_DIR}/cmake/version.cmake
  BYPRODUCTS ${SPINFLEX_VERSION_SOURCE}
  COMMENT "spinflex version")

add_library(spinflex_core STATIC src/core/error.cpp src/core/process_memory.cpp src/core/stop_signal.cpp src/core/yaml_config.cpp ${SPINFLEX_VERSION_SOURCE})
add_dependencies(spinflex_core spinflex_version_source)
target_include_directories(spinflex_core PUBLIC ${CMAKE_SOURCE_DIR}/src)
target_link_libraries(spinflex_core PUBLIC yaml-cpp)

add_library(spinflex_mesh STATIC
  src/mesh/cell_type.cpp src/mesh/mesh.cpp src/mesh/text_cursor.cpp src/mesh/quality.cpp
  src/mesh/readers/mesh_reader.cpp src/mesh/readers/gmsh_reader.cpp src/mesh/readers/su2_reader.cpp)
target_link_libraries(spinflex_mesh PUBLIC spinflex_core)

add_library(spinflex_parallel STATIC
  src/parallel/communicator.cpp src/parallel/halo_exchange.cpp src/parallel/hdf5_access.cpp)
target_link_libraries(spinflex_parallel PUBLIC spinflex_mesh MPI::MPI_CXX PkgConfig::HDF5MPI)

add_library(spinflex_hdf5 STATIC src/io/hdf5_file.cpp src/io/collective_write.cpp)
target_link_libraries(spinflex_hdf5 PUBLIC spinflex_parallel)

add_library(spinflex_partition STATIC
  partition/metis_partitioner.cpp partition/distributed_mesh.cpp partition/partition_file.cpp
  partition/mesh_fingerprint.cpp partition/file_digest.cpp)
target_include_directories(spinflex_partition PUBLIC ${CMAKE_SOURCE_DIR} ${METIS_INCLUDE_DIR})
target_link_libraries(spinflex_partition PUBLIC spinflex_hdf5 ${METIS_LIBRARY})

add_library(spinflex_io STATIC src/io/field_writer.cpp src/io/xdmf_writer.cpp
  src/io/time_history.cpp src/io/checkpoint.cpp src/io/provenance.cpp src/io/surface_series.cpp)
target_link_libraries(spinflex_io PUBLIC spinflex_partition)

add_library(spinflex_flow STATIC src/flow/flux/physical_flux.cpp src/flow/flux/roe.cpp
  src/flow/flux/ausm_plus.cpp src/flow/flux/rusanov.cpp src/flow/bc/boundary_condition.cpp src/flow/bc/slip_wall.cpp
  src/flow/bc/symmetry.cpp src/flow/bc/farfield.cpp src/flow/bc/supersonic_inflow.cpp
  src/flow/bc/supersonic_outflow.cpp src/flow/gradients.cpp src/flow/ale_geometry.cpp src/flow/flow_solver.cpp
  src/flow/newton_krylov.cpp src/flow/step_start.cpp src/flow/residual_peak.cpp src/flow/block_preconditioner.cpp src/flow/linear/gmres.cpp src/flow/linear/anderson.cpp src/flow/anderson_iteration.cpp src/flow/flow_config.cpp src/flow/cfl_control.cpp src/flow/flutter_freestream.cpp
  src/flow/freestream_similarity.cpp)
target_link_libraries(spinflex_flow PUBLIC spinflex_io Eigen3::Eigen)

add_library(spinflex_motion STATIC src/motion/rigid_motion.cpp src/motion/rbf_basis.cpp src/motion/point_grid.cpp
  src/motion/rbf_interpolation.cpp src/motion/mesh_motion.cpp)
target_link_libraries(spinflex_motion PUBLIC spinflex_io Eigen3::Eigen)

add_library(spinflex_structure STATIC
  src/structure/beam_model.cpp src/structure/modal_model.cpp src/structure/spinning_terms.cpp
  src/structure/state_space.cpp src/structure/hlm_integrator.cpp src/structure/exact_integrator.cpp
  src/structure/natural_frequencies.cpp src/structure/agard_modes.cpp src/structure/modal_file.cpp
  src/structure/thin_plate_spline.cpp src/structure/grid_bilinear_shapes.cpp
  src/structure/structure_config.cpp)
target_link_libraries(spinflex_structure PUBLIC spinflex_io Eigen3::Eigen yaml-cpp)

add_library(spinflex_analysis STATIC src/analysis/matrix_pencil.cpp src/analysis/flutter_search.cpp)
target_link_libraries(spinflex_analysis PUBLIC spinflex_core Eigen3::Eigen)

add_library(spinflex_coupling STATIC src/coupling/modal_interface.cpp
  src/coupling/structure_participant.cpp src/coupling/aeroelastic_case.cpp src/coupling/aeroelastic_step.cpp
  src/coupling/moving_parts.cpp)
target_link_libraries(spinflex_coupling PUBLIC spinflex_structure spinflex_motion spinflex_flow)

add_executable(spinflex src/app/main.cpp src/app/command_info.cpp src/app/command_partition.cpp
  src/app/command_run.cpp src/app/command_modes.cpp src/app/flow_run.cpp src/app/run_outputs.cpp
  src/app/unsteady_run.cpp src/app/history_identification.cpp src/app/command_damping.cpp
  src/app/command_flutter.cpp src/app/stop_check.cpp)
target_include_directories(spinflex PRIVATE ${CLI11_INCLUDE_DIR})
# Large arrays on transparent huge pages: a replacement of operator new, linked as objects
# into the executables (src/core/huge_page_allocation.cpp says why).
add_library(spinflex_huge_pages OBJECT src/core/huge_page_allocation.cpp)
target_link_libraries(spinflex PRIVATE spinflex_coupling spinflex_analysis spinflex_huge_pages)

# --- tests
enable_testing()
add_subdirectory(tests)
add_subdirectory(bench)
