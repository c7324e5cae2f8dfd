# lmi: the LMI modelling layer, compiled to sdp/.
file(GLOB lmi_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(lmi STATIC ${lmi_sources})
add_library(delaylmi::lmi ALIAS lmi)
target_include_directories(lmi
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(lmi PUBLIC sdp Eigen3::Eigen PRIVATE fmt::fmt $<BUILD_INTERFACE:delaylmi_warnings>)
