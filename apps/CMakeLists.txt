# Case executables: each a short recipe over the shared case runner.
add_library(cdem_case STATIC common/case.cpp common/case_options.cpp common/restart.cpp)
target_include_directories(cdem_case PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(cdem_case PUBLIC cdem::fem cdem::pcmm cdem::coupling CLI11::CLI11)

set(CDEM_APPS cdem_run gravity_column wave_bar uniaxial_compression blade_soil water_blocks contact_burst)
foreach(app ${CDEM_APPS})
  add_executable(${app} ${app}.cpp)
  target_link_libraries(${app} PRIVATE cdem_case)
endforeach()
if(CDEM_BUILD_APPS)
  install(TARGETS ${CDEM_APPS} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
