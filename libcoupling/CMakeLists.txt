# libcoupling: point-edge springs (particle-edge, vertex-edge) and rigid walls, over both solvers.
file(GLOB CDEM_COUPLING_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(cdem_coupling ${CDEM_COUPLING_SOURCES})
add_library(cdem::coupling ALIAS cdem_coupling)
target_include_directories(cdem_coupling PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(cdem_coupling PROPERTIES EXPORT_NAME coupling)
target_link_libraries(cdem_coupling PUBLIC cdem::fem cdem::pcmm)
