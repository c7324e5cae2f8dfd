cmake_minimum_required(VERSION 3.25)
project(delaylmi VERSION 0.2.0 LANGUAGES CXX
  DESCRIPTION "LMI/SDP stability analysis and controller design for time-delay systems")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(DELAYLMI_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DELAYLMI_WERROR "Treat warnings as errors" OFF)
option(DELAYLMI_BUILD_TESTS "Build the GoogleTest suites" ON)
option(DELAYLMI_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(Warnings)
include(GNUInstallDirs)

# Keep assertions of our own code and Eigen's in the sanitizer test build.
if(DELAYLMI_SANITIZE)
  string(REPLACE "-DNDEBUG" "" CMAKE_CXX_FLAGS_RELWITHDEBINFO "${CMAKE_CXX_FLAGS_RELWITHDEBINFO}")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # Compile time (CI has 2 cores): line tables only (-g1) still give file:line in every
  # sanitizer stack trace, and all but the SDP solver and the LMI layer — the tests, the CLI,
  # the benchmarks, analysis/ and problems/ — are compiled at -O1 (DELAYLMI_LIGHT_OPTIMIZATION,
  # added to those targets). sdp/ and lmi/ keep -O2: most of the tests' run time is spent there.
  string(REGEX REPLACE "(^| )-g( |$)" "\\1-g1\\2" CMAKE_CXX_FLAGS_RELWITHDEBINFO
    "${CMAKE_CXX_FLAGS_RELWITHDEBINFO}")
  set(DELAYLMI_LIGHT_OPTIMIZATION -O1)
else()
  set(DELAYLMI_LIGHT_OPTIMIZATION "")
endif()

# Dependencies (Debian packages named in scripts/setup.sh). All are required: a missing one
# stops the configuration with its name.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
set(BLA_VENDOR OpenBLAS)  # OpenBLAS's LAPACK too (dpotri); the reference BLAS is ≈ 5× slower
find_package(BLAS REQUIRED)
find_package(LAPACK REQUIRED)
find_package(CHOLMOD REQUIRED)  # cmake/FindCHOLMOD.cmake
find_package(ZLIB REQUIRED)
find_package(fmt REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(NLopt REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET GLOBAL ipopt)
pkg_check_modules(GMPXX REQUIRED IMPORTED_TARGET GLOBAL gmpxx)  # exact rational arithmetic
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)
# Sweeps across machines (sweep/) when MPI is there (Debian: libopenmpi-dev); without it the
# sweep runs on one machine and refuses a multi-rank launch with a message. The C API only.
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI COMPONENTS CXX)

# Eigen's dense products and triangular solves go through OpenBLAS (run-time dispatched SIMD
# kernels); Eigen alone compiles for baseline x86-64 only. Every translation unit that includes
# Eigen must see the same setting, so it is a usage requirement of the sdp library (and thus of
# everything linking it, inside the project and in users' projects). Not in the sanitizer build:
# OpenBLAS's SIMD kernels read a few elements past the end of their operands (harmless, but
# AddressSanitizer's guard pages turn it into a SEGV, seen in zgemv_n_HASWELL); that build tests
# Eigen's own kernels instead.
if(DELAYLMI_SANITIZE)
  set(DELAYLMI_USE_BLAS OFF)
else()
  set(DELAYLMI_USE_BLAS ON)
endif()

add_subdirectory(sdp)
add_subdirectory(lmi)
add_subdirectory(analysis)
add_subdirectory(problems)
add_subdirectory(sweep)
add_subdirectory(reproduce)
add_subdirectory(cli)

if(DELAYLMI_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(DELAYLMI_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(benchmarks)
endif()

include(Install)  # cmake/Install.cmake: headers, libraries, the program, delaylmiConfig.cmake
