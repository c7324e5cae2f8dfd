# sweep: parameter sweeps of one analysis over a grid of problem-file values, on worker threads.
file(GLOB sweep_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(sweep STATIC ${sweep_sources})
add_library(delaylmi::sweep ALIAS sweep)
target_include_directories(sweep
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(sweep
  PUBLIC problems analysis Threads::Threads
  PRIVATE fmt::fmt tomlplusplus::tomlplusplus $<BUILD_INTERFACE:delaylmi_warnings>)
if(TARGET MPI::MPI_CXX)
  target_link_libraries(sweep PRIVATE MPI::MPI_CXX)
  target_compile_definitions(sweep PRIVATE DELAYLMI_WITH_MPI)
  message(STATUS "sweep: with MPI ${MPI_CXX_VERSION}")
else()
  message(STATUS "sweep: without MPI (libopenmpi-dev not found): no multi-rank sweeps")
endif()
