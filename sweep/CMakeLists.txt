# sweep: parameter sweeps of one analysis over a grid of problem-file values, on worker threads.
find_package(Threads REQUIRED)
file(GLOB sweep_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(sweep STATIC ${sweep_sources})
add_library(delaylmi::sweep ALIAS sweep)
target_include_directories(sweep
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(sweep
  PUBLIC problems analysis Threads::Threads
  PRIVATE fmt::fmt tomlplusplus::tomlplusplus $<BUILD_INTERFACE:delaylmi_warnings>)
