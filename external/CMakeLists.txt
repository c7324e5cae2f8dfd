# external: the compiled parts of two libraries delaylmi uses, {fmt} and toml++, built from the
# Debian packages' own headers into static libraries, instead of linking libfmt.so and
# libtomlplusplus.so. Those two are the only shared C++ libraries delaylmi needs; without them
# the `delaylmi` executable can link libstdc++ statically (cli/CMakeLists.txt) and the run-time
# linker has only C libraries (libc, libm) to relocate. Start-up of a small solve
# is bound by that work: a C++ "hello" linked like the old delaylmi takes 6.8 ms wall, linked
# like the new one 3.9 ms (perf stat -r 100, this machine kind).
# Targets: delaylmi::fmt and delaylmi::toml, used in place of fmt::fmt and
# tomlplusplus::tomlplusplus.
get_target_property(fmt_include_dirs fmt::fmt INTERFACE_INCLUDE_DIRECTORIES)
add_library(delaylmi_fmt STATIC fmt_implementation.cpp)
target_include_directories(delaylmi_fmt SYSTEM PUBLIC ${fmt_include_dirs})
add_library(delaylmi::fmt ALIAS delaylmi_fmt)

get_target_property(toml_include_dirs tomlplusplus::tomlplusplus INTERFACE_INCLUDE_DIRECTORIES)
add_library(delaylmi_toml STATIC toml_implementation.cpp)
target_include_directories(delaylmi_toml SYSTEM PUBLIC ${toml_include_dirs})
target_compile_definitions(delaylmi_toml PUBLIC TOML_HEADER_ONLY=0)
add_library(delaylmi::toml ALIAS delaylmi_toml)

# METIS on demand for the static CHOLMOD (see metis_on_demand.cpp); only with the static chain.
if(DELAYLMI_METIS_ON_DEMAND)
  add_library(delaylmi_metis_on_demand STATIC metis_on_demand.cpp)
  target_compile_definitions(delaylmi_metis_on_demand PRIVATE
    DELAYLMI_METIS_LIBRARY="${DELAYLMI_METIS_LIBRARY}")
  target_link_libraries(delaylmi_metis_on_demand PRIVATE ${CMAKE_DL_LIBS} delaylmi_warnings)
endif()
