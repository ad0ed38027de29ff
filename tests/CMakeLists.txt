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

# The scene files against their JSON Schema (docs/scene.schema.json, docs/scenes.md), through
# scripts/validate_scenes.py with Debian's python3-jsonschema: every scene valid, and a copy of each
# with an unknown key in any of its objects invalid (the schema is as strict as the reader).
find_package(Python3 COMPONENTS Interpreter)
set(CDEM_SCHEMA_PYTHON_OK FALSE)
if(Python3_Interpreter_FOUND)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import jsonschema.validators"
                  RESULT_VARIABLE CDEM_JSONSCHEMA_RC OUTPUT_QUIET ERROR_QUIET)
  if(CDEM_JSONSCHEMA_RC EQUAL 0)
    set(CDEM_SCHEMA_PYTHON_OK TRUE)
  endif()
endif()
if(CDEM_SCHEMA_PYTHON_OK)
  file(GLOB CDEM_SCENES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/scenes/*.json)
  add_test(NAME SceneSchema.ScenesAreValid
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/validate_scenes.py ${CDEM_SCENES})
  add_test(NAME SceneSchema.UnknownKeysAreRejected
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/validate_scenes.py --mutate ${CDEM_SCENES})
else()
  message(WARNING "python3 with the jsonschema module (Debian: python3-jsonschema) not found: "
                  "the SceneSchema tests are not registered")
endif()
