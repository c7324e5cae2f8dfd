# reproduce: the rows of `delaylmi reproduce` (published vs computed), one source file per group.
# Internal: not installed or exported (the SDPLIB group reads the source tree's tests/data).
file(GLOB reproduce_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(reproduce STATIC ${reproduce_sources})
add_library(delaylmi::reproduce ALIAS reproduce)
target_include_directories(reproduce PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(reproduce
  PUBLIC problems analysis
  PRIVATE fmt::fmt delaylmi_warnings)
target_compile_options(reproduce PRIVATE ${DELAYLMI_LIGHT_OPTIMIZATION})
# The bundled SDPLIB instances, found relative to the source tree.
target_compile_definitions(reproduce PRIVATE DELAYLMI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
