file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/commands/*.cpp)
add_executable(delaylmi ${cli_sources})
target_include_directories(delaylmi PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(delaylmi PRIVATE ${DELAYLMI_LIGHT_OPTIMIZATION})
target_link_libraries(delaylmi PRIVATE sdp analysis problems CLI11::CLI11 delaylmi::fmt nlohmann_json::nlohmann_json
  delaylmi::toml delaylmi_warnings)
if(TARGET lmi)
  target_link_libraries(delaylmi PRIVATE lmi)
endif()
# C++ run time linked statically where the top level chose it (start-up time; the only shared
# C++ libraries are gone, see external/CMakeLists.txt). Ipopt, loaded by dlopen when asked for,
# brings its own shared libstdc++; only its C interface crosses, so the two never mix.
if(DELAYLMI_STATIC_RUNTIME)
  target_link_options(delaylmi PRIVATE -static-libstdc++ -static-libgcc)
endif()
# Bundled data the main job reads (SDPLIB instances), found relative to the source tree.
target_compile_definitions(delaylmi PRIVATE DELAYLMI_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# One translation unit for the whole program (CMake's unity build): CLI11's headers define
# eight validator objects per translation unit, constructed before main() in each — nine
# command files took ≈ 0.3 ms of start-up on their own (a page fault per file's code, data and
# heap), ≈ 5 % of a small SDP's wall time.
set_target_properties(delaylmi PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
