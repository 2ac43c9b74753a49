cmake_minimum_required(VERSION 3.22)
project(sluice VERSION 0.1.0 LANGUAGES CXX)

# Sluice: incompressible SPH with unified semi-analytical walls and open boundaries.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(GTest REQUIRED)
# FindHDF5 compiles a C test program to find the C library, so C must be enabled for it.
enable_language(C)
find_package(HDF5 REQUIRED COMPONENTS C)

add_compile_options(-Wall -Wextra -Wpedantic)

enable_testing()
add_subdirectory(solver)
