# Fuzz harnesses (docs/testing.md "Fuzzing"), each built two ways:
#  - fuzz_<name>_replay, with replay_main.cpp, by any compiler: ctest replays the seed corpus
#    (corpus/<name>/) and the inputs of past findings (regressions/<name>/) through it;
#  - fuzz_<name>, a libFuzzer binary for campaigns, with CDEM_FUZZ=ON (clang only).
add_library(cdem_fuzz_support STATIC input_file.cpp)
target_link_libraries(cdem_fuzz_support PUBLIC cdem::fem)

set(CDEM_FUZZ_HARNESSES scene mesh particles)
foreach(h ${CDEM_FUZZ_HARNESSES})
  set(targets fuzz_${h}_replay)
  add_executable(fuzz_${h}_replay fuzz_${h}.cpp asan_options.cpp replay_main.cpp)
  if(CDEM_FUZZ)
    add_executable(fuzz_${h} fuzz_${h}.cpp asan_options.cpp)
    target_link_options(fuzz_${h} PRIVATE -fsanitize=fuzzer)
    list(APPEND targets fuzz_${h})
  endif()
  foreach(t ${targets})
    target_link_libraries(${t} PRIVATE cdem_case cdem_fuzz_support ${VTK_LIBRARIES})
    target_compile_definitions(${t} PRIVATE CDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    vtk_module_autoinit(TARGETS ${t} MODULES ${VTK_LIBRARIES})
  endforeach()
  if(CDEM_BUILD_TESTS)
    add_test(NAME fuzz.${h}.corpus COMMAND fuzz_${h}_replay ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${h})
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${h})
      add_test(NAME fuzz.${h}.regressions COMMAND fuzz_${h}_replay ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${h})
    endif()
  endif()
endforeach()
# The sanitizer build (CMake preset asan) builds cdem_tests only; the replays come with it, so
# that ctest finds them there too.
if(TARGET cdem_tests)
  foreach(h ${CDEM_FUZZ_HARNESSES})
    add_dependencies(cdem_tests fuzz_${h}_replay)
  endforeach()
endif()
