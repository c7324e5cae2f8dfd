# problems: plant models and published parameter sets (problems/<source>/...).
file(GLOB problems_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/src/*.cpp)
file(GLOB problems_include_dirs LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/*/include)
add_library(problems STATIC ${problems_sources})
add_library(delaylmi::problems ALIAS problems)
foreach(dir IN LISTS problems_include_dirs)
  target_include_directories(problems PUBLIC $<BUILD_INTERFACE:${dir}>)
endforeach()
target_include_directories(problems PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(problems
  PUBLIC analysis Eigen3::Eigen
  PRIVATE fmt::fmt tomlplusplus::tomlplusplus $<BUILD_INTERFACE:delaylmi_warnings>)
target_compile_options(problems PRIVATE ${DELAYLMI_LIGHT_OPTIMIZATION})
target_compile_definitions(problems PRIVATE DELAYLMI_PROBLEMS_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
