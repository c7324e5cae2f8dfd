# sdp: the primal-dual interior-point SDP solver and SDPA file I/O.
file(GLOB sdp_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(sdp STATIC ${sdp_sources})
add_library(delaylmi::sdp ALIAS sdp)
target_include_directories(sdp
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(sdp
  PUBLIC Eigen3::Eigen LAPACK::LAPACK BLAS::BLAS
  PRIVATE CHOLMOD::CHOLMOD ZLIB::ZLIB PkgConfig::GMPXX fmt::fmt $<BUILD_INTERFACE:delaylmi_warnings>)
if(DELAYLMI_USE_BLAS)
  target_compile_definitions(sdp PUBLIC EIGEN_USE_BLAS)
endif()
# The double-double kernels rely on exactly rounded, uncontracted products and sums (no
# a·b + c turned into one fma by the compiler): the same numbers with and without FMA.
set_source_files_properties(src/extended_newton.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# The rigorous bounds' Dot2 sums rely on error-free transformations: no contraction either.
set_source_files_properties(src/rigorous_kernels.cpp src/rigorous_bounds.cpp
  PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
