# One GoogleTest binary per layer: tests/<layer>/*_test.cpp -> <layer>_tests.
include(GoogleTest)

function(delaylmi_layer_tests layer label)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${layer}_tests ${sources})
  target_include_directories(${layer}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${layer}_tests PRIVATE ${DELAYLMI_LIGHT_OPTIMIZATION})
  target_link_libraries(${layer}_tests PRIVATE ${ARGN} GTest::gtest GTest::gtest_main GTest::gmock
    fmt::fmt delaylmi_warnings)
  target_compile_definitions(${layer}_tests PRIVATE
    DELAYLMI_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    DELAYLMI_CLI_PATH="$<TARGET_FILE:delaylmi>"
    DELAYLMI_VERSION="${PROJECT_VERSION}")
  gtest_discover_tests(${layer}_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS "${layer};${label}" TIMEOUT 3000)
endfunction()

delaylmi_layer_tests(sdp fast sdp)
# schur_assembly_test.cpp, constraint_operator_test.cpp, double_double_test.cpp and
# extended_newton_test.cpp check solver internals (sdp/src).
target_include_directories(sdp_tests PRIVATE ${PROJECT_SOURCE_DIR}/sdp/src)
delaylmi_layer_tests(sdp_slow slow sdp)
delaylmi_layer_tests(lmi fast lmi sdp)
delaylmi_layer_tests(analysis fast analysis)
delaylmi_layer_tests(problems fast problems analysis)
delaylmi_layer_tests(sweep fast sweep)
delaylmi_layer_tests(reproduce fast reproduce)
delaylmi_layer_tests(cli fast sdp nlohmann_json::nlohmann_json)
if(TARGET cli_tests)
  add_dependencies(cli_tests delaylmi)
endif()
# tests/cli/sweep_mpi_cli_test.cpp runs `mpirun -np 3 delaylmi sweep` when the program has MPI;
# not under the sanitizers (Open MPI's own allocations would be reported as leaks).
if(TARGET cli_tests AND TARGET MPI::MPI_CXX AND NOT DELAYLMI_SANITIZE)
  target_compile_definitions(cli_tests PRIVATE DELAYLMI_TEST_MPIRUN="${MPIEXEC_EXECUTABLE}")
endif()
