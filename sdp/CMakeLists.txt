find_package(ZLIB REQUIRED)
file(GLOB sdp_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(sdp STATIC ${sdp_sources})
target_include_directories(sdp PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(sdp PUBLIC Eigen3::Eigen PRIVATE CHOLMOD::CHOLMOD ZLIB::ZLIB delaylmi::fmt delaylmi_warnings)
# The double-double kernels rely on exactly rounded, uncontracted products and sums (no
# a·b + c turned into one fma by the compiler): the same numbers with and without FMA.
set_source_files_properties(src/extended_newton.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
