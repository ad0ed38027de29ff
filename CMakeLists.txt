cmake_minimum_required(VERSION 3.20)
project(cdem VERSION 0.1 LANGUAGES CXX)

# C++20, Release by default, warnings on.
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
add_compile_options(-Wall -Wextra)
# sqrt need not set errno (nothing reads it), so loops that take square roots can be vectorized.
# The results do not change.
add_compile_options(-fno-math-errno)
option(CDEM_NATIVE "Optimise for this machine's CPU (-march=native)" ON)
if(CDEM_NATIVE)
  add_compile_options($<$<CONFIG:Release>:-march=native>)
endif()

# Dependencies: Debian packages only (scripts/setup.sh installs them).
find_package(OpenMP REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOXML IOLegacy)
find_package(CGAL REQUIRED)
find_package(GTest REQUIRED)
find_package(benchmark QUIET)
# SuiteSparse 5 ships no CMake package on Debian 12: find CHOLMOD directly.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
add_library(SuiteSparse::CHOLMOD UNKNOWN IMPORTED)
set_target_properties(SuiteSparse::CHOLMOD PROPERTIES IMPORTED_LOCATION "${CHOLMOD_LIBRARY}"
                      INTERFACE_INCLUDE_DIRECTORIES "${CHOLMOD_INCLUDE_DIR}")

add_subdirectory(libfem)
add_subdirectory(libpcmm)
add_subdirectory(libcoupling)
add_subdirectory(apps)

enable_testing()
add_subdirectory(tests)
if(benchmark_FOUND)
  add_subdirectory(bench)
endif()
