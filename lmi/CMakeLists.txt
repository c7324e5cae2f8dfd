# The LMI modelling layer lands with issue 3. Until then this directory builds nothing.
file(GLOB lmi_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
if(lmi_sources)
  add_library(lmi STATIC ${lmi_sources})
  target_include_directories(lmi PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(lmi PUBLIC sdp Eigen3::Eigen PRIVATE delaylmi::fmt delaylmi_warnings)
endif()
