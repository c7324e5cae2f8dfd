# analysis: one library built from every analysis/<area>/src/*.cpp. Each area keeps its public
# headers in analysis/<area>/include/analysis/<area>/. Only analysis/nlp/src includes Ipopt and
# NLopt.
file(GLOB analysis_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/src/*.cpp)
file(GLOB analysis_include_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*/include)
add_library(analysis STATIC ${analysis_sources})
add_library(delaylmi::analysis ALIAS analysis)
foreach(dir IN LISTS analysis_include_dirs)
  target_include_directories(analysis PUBLIC $<BUILD_INTERFACE:${dir}>)
endforeach()
target_include_directories(analysis PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(analysis
  PUBLIC lmi sdp Eigen3::Eigen
  PRIVATE NLopt::nlopt PkgConfig::IPOPT fmt::fmt $<BUILD_INTERFACE:delaylmi_warnings>)
target_compile_options(analysis PRIVATE ${DELAYLMI_LIGHT_OPTIMIZATION})
