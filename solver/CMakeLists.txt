# The version string records the commit, so every run summary says which code produced it.
execute_process(
  COMMAND git describe --always --dirty --tags
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
  OUTPUT_VARIABLE SLUICE_GIT_DESCRIBE
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT SLUICE_GIT_DESCRIBE)
  set(SLUICE_GIT_DESCRIBE "unknown")
endif()
configure_file(src/io/summary/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/sluice/version.hpp @ONLY)

# The solver's modules, one folder and one library each, bottom to top. Each library has its own
# include directory and links only the modules it may use ("inside": privately, for its .cpp files
# only), so an include against this order does not compile. One external dependency per module: SuiteSparse and hypre (with MPI) only in linear, HDF5 only in
# io/output, TOML only in io/scene, JSON only in io/summary.
#   core        vectors, particles, periodicity, errors, messages   Eigen, OpenMP
#   kernels     the Wendland kernel                                core
#   neighbours  cell grid and neighbour lists                      core
#   spec        the scene's parameter structs                      core
#   geometry    boundary mesh, gamma, lattice fill                 spec; neighbours inside
#   operators   the USAW discretisation and its operators          geometry, kernels, neighbours
#   linear      the sparse system and the PPE solvers              spec
#   physics     the projection step, openings, energy budget       operators, linear, spec
#   io/scene    scene reading                                      spec
#   io/output   snapshots and checkpoints                          core
#   io/summary  the run summary                                    core
#   io/probes   probes                                             operators, spec
#   app         the flow run, operator check, resource estimate    spec, geometry, io/output;
#               and restart check                                  physics, operators, io/probes,
#                                                                  io/summary inside

add_library(sluice_core INTERFACE)
target_include_directories(sluice_core INTERFACE src/core)
target_link_libraries(sluice_core INTERFACE Eigen3::Eigen OpenMP::OpenMP_CXX)

add_library(sluice_kernels INTERFACE)
target_include_directories(sluice_kernels INTERFACE src/kernels)
target_link_libraries(sluice_kernels INTERFACE sluice_core)

add_library(sluice_neighbours INTERFACE)
target_include_directories(sluice_neighbours INTERFACE src/neighbours)
target_link_libraries(sluice_neighbours INTERFACE sluice_core)

add_library(sluice_spec
  src/spec/linear_solver_options.cpp
  src/spec/manufactured_field.cpp
)
target_include_directories(sluice_spec PUBLIC src/spec)
target_link_libraries(sluice_spec PUBLIC sluice_core)

add_library(sluice_geometry
  src/geometry/boundary_mesh_2d.cpp
  src/geometry/gamma_2d.cpp
  src/geometry/lattice_fill_2d.cpp
  src/geometry/boundary_mesh_3d.cpp
  src/geometry/surface_shapes_3d.cpp
  src/geometry/surface_readers.cpp
  src/geometry/gamma_3d.cpp
  src/geometry/lattice_fill_3d.cpp
)
target_include_directories(sluice_geometry PUBLIC src/geometry)
target_link_libraries(sluice_geometry PUBLIC sluice_spec PRIVATE sluice_neighbours)

add_library(sluice_operators
  src/operators/usaw_discretisation_2d.cpp
)
target_include_directories(sluice_operators PUBLIC src/operators)
target_link_libraries(sluice_operators PUBLIC sluice_geometry sluice_kernels sluice_neighbours)

# UMFPACK (SuiteSparse) is the direct PPE solver; Debian keeps its headers in include/suitesparse.
find_library(UMFPACK_LIBRARY umfpack REQUIRED)
find_path(UMFPACK_INCLUDE_DIR umfpack.h PATH_SUFFIXES suitesparse REQUIRED)
# hypre (BoomerAMG): Debian ships the Open MPI build without a CMake or pkg-config file, so it is
# found by hand and linked with MPI's C library; both stay private to the linear module.
find_package(MPI REQUIRED COMPONENTS C)
find_library(HYPRE_LIBRARY HYPRE REQUIRED)
find_path(HYPRE_INCLUDE_DIR HYPRE.h PATH_SUFFIXES hypre REQUIRED)
add_library(sluice_linear
  src/linear/boomeramg_bicgstab.cpp
  src/linear/linear_solver.cpp
)
target_include_directories(sluice_linear PUBLIC src/linear
                           PRIVATE ${UMFPACK_INCLUDE_DIR} ${HYPRE_INCLUDE_DIR})
target_link_libraries(sluice_linear PUBLIC sluice_spec
                      PRIVATE ${UMFPACK_LIBRARY} ${HYPRE_LIBRARY} MPI::MPI_C)
# mpi.h in C++ pulls in the MPI C++ bindings (another library) unless told not to.
target_compile_definitions(sluice_linear PRIVATE OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)

add_library(sluice_scene
  src/io/scene/scene.cpp
  src/io/scene/scene_keys.cpp
)
target_include_directories(sluice_scene PUBLIC src/io/scene)
target_link_libraries(sluice_scene PUBLIC sluice_spec PRIVATE tomlplusplus::tomlplusplus)

add_library(sluice_physics
  src/physics/open_boundaries_2d.cpp
  src/physics/ppe_assembly_2d.cpp
  src/physics/projection_step_2d.cpp
  src/physics/temperature_2d.cpp
  src/physics/k_epsilon_2d.cpp
  src/physics/implicit_viscous_2d.cpp
)
target_include_directories(sluice_physics PUBLIC src/physics)
target_link_libraries(sluice_physics PUBLIC sluice_operators sluice_linear sluice_spec)

# HDF5 stays private: only snapshot_writer.cpp and checkpoint.cpp use it.
add_library(sluice_output
  src/io/output/snapshot_writer.cpp
  src/io/output/checkpoint.cpp
)
target_include_directories(sluice_output PUBLIC src/io/output)
target_link_libraries(sluice_output PUBLIC sluice_core PRIVATE HDF5::HDF5)

add_library(sluice_summary
  src/io/summary/run_summary.cpp
)
target_include_directories(sluice_summary PUBLIC src/io/summary ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(sluice_summary PRIVATE sluice_core nlohmann_json::nlohmann_json)
target_compile_definitions(sluice_summary PUBLIC SLUICE_CXX_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
  SLUICE_BUILD_TYPE="${CMAKE_BUILD_TYPE}")

add_library(sluice_probes
  src/io/probes/probes_2d.cpp
)
target_include_directories(sluice_probes PUBLIC src/io/probes)
target_link_libraries(sluice_probes PUBLIC sluice_operators sluice_spec)

add_library(sluice_app
  src/app/flow_run_2d.cpp
  src/app/interrupt.cpp
  src/app/operator_check.cpp
  src/app/resource_estimate.cpp
  src/app/restart_check_2d.cpp
)
target_include_directories(sluice_app PUBLIC src/app)
target_link_libraries(sluice_app PUBLIC sluice_spec sluice_geometry sluice_output
  PRIVATE sluice_physics sluice_probes sluice_summary sluice_operators)

add_executable(sluice app/sluice_main.cpp)
target_link_libraries(sluice PRIVATE sluice_app sluice_scene sluice_summary CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(sluice_unit_tests
  tests/boundary_mesh_2d_test.cpp
  tests/cell_list_test.cpp
  tests/gamma_2d_test.cpp
  tests/lattice_fill_2d_test.cpp
  tests/linear_solver_test.cpp
  tests/boomeramg_bicgstab_test.cpp
  tests/scene_test.cpp
  tests/scene_keys_test.cpp
  tests/resource_estimate_test.cpp
  tests/run_summary_test.cpp
  tests/usaw_operators_test.cpp
  tests/wendland_kernel_test.cpp
  tests/snapshot_writer_test.cpp
  tests/checkpoint_test.cpp
  tests/restart_check_2d_test.cpp
  tests/flow_run_2d_test.cpp
  tests/open_boundaries_2d_test.cpp
  tests/solitary_wave_test.cpp
  tests/landing_step_test.cpp
  tests/energy_budget_test.cpp
  tests/ppe_assembly_2d_test.cpp
  tests/moving_wall_2d_test.cpp
  tests/temperature_2d_test.cpp
  tests/probes_2d_test.cpp
  tests/k_epsilon_test.cpp
  tests/velocity_filter_test.cpp
  tests/implicit_viscous_2d_test.cpp
  tests/gauss_legendre_test.cpp
  tests/boundary_mesh_3d_test.cpp
  tests/surface_readers_test.cpp
  tests/gamma_3d_test.cpp
  tests/lattice_fill_3d_test.cpp
)
# The tests reach into every module, and read HDF5, TOML and JSON files themselves.
target_link_libraries(sluice_unit_tests PRIVATE sluice_app sluice_physics sluice_probes sluice_summary
  sluice_output sluice_scene sluice_operators sluice_linear sluice_geometry sluice_spec
  GTest::gtest_main tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json HDF5::HDF5)
target_compile_definitions(sluice_unit_tests PRIVATE SLUICE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
include(GoogleTest)
gtest_discover_tests(sluice_unit_tests DISCOVERY_TIMEOUT 60)

# The scene reader's libFuzzer target (clang only): cmake -DSLUICE_FUZZ=ON with
# -fsanitize=fuzzer-no-link,address,undefined in CMAKE_CXX_FLAGS; .ci/sanitize does both.
option(SLUICE_FUZZ "build the libFuzzer target scene_fuzzer (clang)" OFF)
if(SLUICE_FUZZ)
  add_executable(scene_fuzzer fuzz/scene_fuzzer.cpp)
  target_link_libraries(scene_fuzzer PRIVATE sluice_app sluice_scene)
  target_link_options(scene_fuzzer PRIVATE -fsanitize=fuzzer)
endif()
