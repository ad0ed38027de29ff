# One GoogleTest executable; ctest sees each test separately.
include(GoogleTest)
file(GLOB CDEM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(cdem_tests ${CDEM_TEST_SOURCES})
target_link_libraries(cdem_tests PRIVATE cdem_case Eigen3::Eigen PkgConfig::HDF5 ${VTK_LIBRARIES} GTest::gtest_main)
target_compile_definitions(cdem_tests PRIVATE CDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
vtk_module_autoinit(TARGETS cdem_tests MODULES ${VTK_LIBRARIES})
# The case executables find the scenes beside their build tree; a build outside the source tree
# needs CDEM_DATA_DIR (apps/common/case.hpp, data_dir).
gtest_discover_tests(cdem_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 ENVIRONMENT "CDEM_DATA_DIR=${PROJECT_SOURCE_DIR}")
# The case tests run the case executables, as a user would, and read their summary.json.
add_dependencies(cdem_tests cdem_run gravity_column wave_bar uniaxial_compression blade_soil water_blocks contact_burst)
target_compile_definitions(cdem_tests PRIVATE CDEM_APPS_DIR="$<TARGET_FILE_DIR:wave_bar>")
