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
# Off by default: a binary's results then do not depend on the CPU it was built on (fused
# multiply-adds and vector widths change the last bits). Benchmarks turn it on
# (docs/performance.md).
option(CDEM_NATIVE "Optimise for this machine's CPU (-march=native)" OFF)
option(CDEM_BUILD_TESTS "Build the tests" ON)
option(CDEM_BUILD_APPS "Build the case executables" ON)
if(CDEM_NATIVE)
  add_compile_options($<$<CONFIG:Release>:-march=native>)
endif()
# AddressSanitizer with UndefinedBehaviorSanitizer (scripts/test-sanitizers.sh, docs/testing.md).
# Any undefined-behaviour finding aborts, as an address finding does, so a test cannot pass over it.
option(CDEM_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(CDEM_SANITIZE)
  set(CDEM_SANITIZE_FLAGS -fsanitize=address,undefined -fno-omit-frame-pointer
      -fno-sanitize-recover=undefined)
  add_compile_options(${CDEM_SANITIZE_FLAGS})
  add_link_options(${CDEM_SANITIZE_FLAGS})
endif()
# libFuzzer harnesses for the readers (fuzz/, docs/testing.md "Fuzzing"): every library is
# instrumented for the fuzzer's coverage and built with AddressSanitizer and UndefinedBehaviorSanitizer;
# the harnesses link libFuzzer itself. Clang only: GCC has no libFuzzer. Without it, the harnesses'
# corpus replays are still built and tested.
option(CDEM_FUZZ "Build the libFuzzer harnesses (clang)" OFF)
if(CDEM_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "CDEM_FUZZ needs clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}: configure with "
                        "-DCMAKE_CXX_COMPILER=clang++-16 (docs/testing.md)")
  endif()
  if(CDEM_SANITIZE)
    message(FATAL_ERROR "CDEM_FUZZ already builds with the sanitizers; leave CDEM_SANITIZE off")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# Dependencies: Debian packages only (scripts/setup.sh installs them).
find_package(OpenMP REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3 REQUIRED)
find_package(VTK REQUIRED COMPONENTS CommonCore CommonDataModel IOXML IOLegacy)
find_package(CGAL REQUIRED)
# Checkpoints (libfem checkpoint.hpp): HDF5's C library, the serial build, through its pkg-config
# file (FindHDF5 needs the C language enabled; hdf5.pc may name the MPI build).
find_package(PkgConfig REQUIRED)
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5-serial)
if(CDEM_BUILD_TESTS)
  find_package(GTest REQUIRED)
  find_package(benchmark QUIET)
endif()
# SuiteSparse 5 ships no CMake package on Debian 12: find CHOLMOD directly.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(CHOLMOD_LIBRARY cholmod REQUIRED)
add_library(SuiteSparse::CHOLMOD UNKNOWN IMPORTED)
set_target_properties(SuiteSparse::CHOLMOD PROPERTIES IMPORTED_LOCATION "${CHOLMOD_LIBRARY}"
                      INTERFACE_INCLUDE_DIRECTORIES "${CHOLMOD_INCLUDE_DIR}")

include(GNUInstallDirs)
add_subdirectory(libfem)
add_subdirectory(libpcmm)
add_subdirectory(libcoupling)
if(CDEM_BUILD_APPS OR CDEM_BUILD_TESTS OR CDEM_FUZZ)  # the tests run the case executables; the scene harness builds cases
  find_package(CLI11 REQUIRED)  # the executables' options (apps/common/case_options.hpp)
  add_subdirectory(apps)
endif()
if(CDEM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
if(CDEM_BUILD_TESTS OR CDEM_FUZZ)
  add_subdirectory(fuzz)
endif()

# Installation: the headers, the three libraries and a package config with the targets cdem::fem,
# cdem::pcmm and cdem::coupling (examples/consumer uses them); the executables with the scenes,
# scripts and meshes they read, in <prefix>/share/cdem.
include(CMakePackageConfigHelpers)
install(TARGETS cdem_fem cdem_pcmm cdem_coupling EXPORT cdemTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
foreach(lib libfem libpcmm libcoupling)
  install(DIRECTORY ${lib}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
install(EXPORT cdemTargets NAMESPACE cdem:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cdem)
configure_package_config_file(cmake/cdemConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/cdemConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cdem)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/cdemConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/cdemConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/cdemConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cdem)
if(CDEM_BUILD_APPS)
  install(DIRECTORY scenes scripts meshes DESTINATION ${CMAKE_INSTALL_DATADIR}/cdem USE_SOURCE_PERMISSIONS)
endif()
