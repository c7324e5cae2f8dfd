# `cmake --install`: the public headers, the five libraries, the program and a CMake package, so
# that a user's project does
#   find_package(delaylmi REQUIRED)
#   target_link_libraries(app PRIVATE delaylmi::lmi)   # or ::sdp, ::analysis, ::problems, ::sweep
# The exported targets carry their include directories, EIGEN_USE_BLAS and their dependencies
# (the package's config file finds them again: cmake/delaylmiConfig.cmake.in). examples/ holds
# two such projects, built against the installed tree by scripts/test.sh.
include(CMakePackageConfigHelpers)

install(DIRECTORY ${PROJECT_SOURCE_DIR}/sdp/include/ ${PROJECT_SOURCE_DIR}/lmi/include/
                  ${PROJECT_SOURCE_DIR}/sweep/include/
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
file(GLOB area_include_dirs LIST_DIRECTORIES true ${PROJECT_SOURCE_DIR}/analysis/*/include
     ${PROJECT_SOURCE_DIR}/problems/*/include)
foreach(dir IN LISTS area_include_dirs)
  install(DIRECTORY ${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()

install(TARGETS sdp lmi analysis problems sweep EXPORT delaylmiTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS delaylmi RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

set(config_dir ${CMAKE_INSTALL_LIBDIR}/cmake/delaylmi)
install(EXPORT delaylmiTargets NAMESPACE delaylmi:: DESTINATION ${config_dir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/delaylmiConfig.cmake.in
  ${PROJECT_BINARY_DIR}/delaylmiConfig.cmake INSTALL_DESTINATION ${config_dir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/delaylmiConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/delaylmiConfig.cmake
              ${PROJECT_BINARY_DIR}/delaylmiConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/FindCHOLMOD.cmake
        DESTINATION ${config_dir})
