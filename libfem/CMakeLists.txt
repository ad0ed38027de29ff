# libfem: the base layer. Blocks (nodes, triangles), the constant-strain-triangle kernel,
# materials, boundary conditions, the shared scheduler, VTK output, scene reading.
file(GLOB CDEM_FEM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(cdem_fem ${CDEM_FEM_SOURCES})
add_library(cdem::fem ALIAS cdem_fem)
target_include_directories(cdem_fem PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(cdem_fem PROPERTIES EXPORT_NAME fem)
target_link_libraries(cdem_fem
  PUBLIC OpenMP::OpenMP_CXX nlohmann_json::nlohmann_json
  PRIVATE Eigen3::Eigen SuiteSparse::CHOLMOD PkgConfig::HDF5 ${VTK_LIBRARIES})
vtk_module_autoinit(TARGETS cdem_fem MODULES ${VTK_LIBRARIES})
# GCC 12 reports a false -Wmaybe-uninitialized inside Eigen's AVX-512 reductions (its own
# intrinsics header, _mm256_undefined_pd); silence it for the one file that uses Eigen.
set_source_files_properties(src/static_elastic.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
# The Mohr-Coulomb return's elastic test runs one trial at a time and in vector lanes, from one
# template: without fused multiply-adds both round every operation alike, so a trial is decided the
# same either way (test MohrCoulomb.LanesElasticTestIsTheReturns).
set_source_files_properties(src/mohr_coulomb_admissible.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
