# libpcmm: particles, bin grid, contact lists, element builder (CGAL-validated), PCMM forces.
# Built on libfem's kernel and materials.
file(GLOB CDEM_PCMM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(cdem_pcmm ${CDEM_PCMM_SOURCES})
add_library(cdem::pcmm ALIAS cdem_pcmm)
target_include_directories(cdem_pcmm PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                              $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(cdem_pcmm PROPERTIES EXPORT_NAME pcmm)
target_link_libraries(cdem_pcmm PUBLIC cdem::fem PRIVATE CGAL::CGAL)
