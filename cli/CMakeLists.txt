# delaylmi: the command-line program, one executable.
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp)
add_executable(delaylmi ${cli_sources})
target_include_directories(delaylmi PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(delaylmi PRIVATE ${DELAYLMI_LIGHT_OPTIMIZATION})
target_link_libraries(delaylmi PRIVATE sdp lmi analysis problems sweep reproduce CLI11::CLI11 fmt::fmt
  nlohmann_json::nlohmann_json tomlplusplus::tomlplusplus CHOLMOD::CHOLMOD PkgConfig::IPOPT
  NLopt::nlopt delaylmi_warnings)
target_compile_definitions(delaylmi PRIVATE DELAYLMI_VERSION="${PROJECT_VERSION}")
