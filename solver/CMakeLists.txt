# The version string records the commit, so every run summary says which code produced it.
execute_process(
  COMMAND git describe --always --dirty --tags
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
  OUTPUT_VARIABLE SLUICE_GIT_DESCRIBE
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT SLUICE_GIT_DESCRIBE)
  set(SLUICE_GIT_DESCRIBE "unknown")
endif()
configure_file(src/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/sluice/version.hpp @ONLY)

add_library(sluice_core
  src/boundary_mesh_2d.cpp
  src/gamma_2d.cpp
  src/lattice_fill_2d.cpp
  src/manufactured_field.cpp
  src/operator_check.cpp
  src/scene.cpp
  src/run_summary.cpp
  src/usaw_discretisation_2d.cpp
)
target_include_directories(sluice_core PUBLIC src ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(sluice_core PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
target_compile_definitions(sluice_core PUBLIC SLUICE_CXX_COMPILER="${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}"
  SLUICE_BUILD_TYPE="${CMAKE_BUILD_TYPE}")

add_executable(sluice app/sluice_main.cpp)
target_link_libraries(sluice PRIVATE sluice_core CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(sluice_unit_tests
  tests/boundary_mesh_2d_test.cpp
  tests/cell_list_test.cpp
  tests/gamma_2d_test.cpp
  tests/lattice_fill_2d_test.cpp
  tests/scene_test.cpp
  tests/usaw_operators_test.cpp
  tests/wendland_kernel_test.cpp
)
target_link_libraries(sluice_unit_tests PRIVATE sluice_core GTest::gtest_main tomlplusplus::tomlplusplus)
target_compile_definitions(sluice_unit_tests PRIVATE SLUICE_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
include(GoogleTest)
gtest_discover_tests(sluice_unit_tests DISCOVERY_TIMEOUT 60)
