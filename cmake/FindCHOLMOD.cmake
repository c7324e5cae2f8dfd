# FindCHOLMOD: SuiteSparse 5.x ships no CMake config. Defines CHOLMOD::CHOLMOD.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(CHOLMOD_LIBRARY cholmod)
find_library(SUITESPARSE_CONFIG_LIBRARY suitesparseconfig)
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(CHOLMOD
  REQUIRED_VARS CHOLMOD_LIBRARY CHOLMOD_INCLUDE_DIR SUITESPARSE_CONFIG_LIBRARY
  FAIL_MESSAGE "CHOLMOD not found: install the Debian package libsuitesparse-dev")
if(CHOLMOD_FOUND AND NOT TARGET CHOLMOD::CHOLMOD)
  add_library(CHOLMOD::CHOLMOD UNKNOWN IMPORTED)
  set_target_properties(CHOLMOD::CHOLMOD PROPERTIES
    IMPORTED_LOCATION "${CHOLMOD_LIBRARY}"
    INTERFACE_SYSTEM_INCLUDE_DIRECTORIES "${CHOLMOD_INCLUDE_DIR}"
    INTERFACE_INCLUDE_DIRECTORIES "${CHOLMOD_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${SUITESPARSE_CONFIG_LIBRARY}")
  # Static chain chosen by the top-level CMakeLists.txt (DELAYLMI_STATIC_DEPS).
  if(CHOLMOD_STATIC_LIBRARIES)
    list(GET CHOLMOD_STATIC_LIBRARIES 0 cholmod_static)
    list(SUBLIST CHOLMOD_STATIC_LIBRARIES 1 -1 cholmod_static_deps)
    set_target_properties(CHOLMOD::CHOLMOD PROPERTIES
      IMPORTED_LOCATION "${cholmod_static}"
      INTERFACE_LINK_LIBRARIES "${cholmod_static_deps}")
  endif()
endif()
