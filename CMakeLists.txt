cmake_minimum_required(VERSION 3.25)
project(delaylmi VERSION 0.1.0 LANGUAGES CXX)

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

# Keep assertions of our own code and Eigen's in the sanitizer test build.
if(DELAYLMI_SANITIZE)
  string(REPLACE "-DNDEBUG" "" CMAKE_CXX_FLAGS_RELWITHDEBINFO "${CMAKE_CXX_FLAGS_RELWITHDEBINFO}")
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # Compile time (CI has 2 cores; the -O2 -g sanitizer build took ≈ 60 of its 90 minutes):
  # line tables only (-g1) still give file:line in every sanitizer stack trace, and all but the
  # SDP solver and the LMI layer — the tests, the CLI, the benchmarks, analysis/ and problems/
  # — are compiled at -O1 (DELAYLMI_LIGHT_OPTIMIZATION, added to those targets). sdp/ and lmi/
  # keep -O2: most of the tests' run time is spent there. Measured per file: -g → -g1 −25 %,
  # -O2 -g → -O1 -g1 −50 %; the whole CI run at -O2 -g took 88 of its 90 minutes.
  string(REGEX REPLACE "(^| )-g( |$)" "\\1-g1\\2" CMAKE_CXX_FLAGS_RELWITHDEBINFO
    "${CMAKE_CXX_FLAGS_RELWITHDEBINFO}")
  set(DELAYLMI_LIGHT_OPTIMIZATION -O1)
else()
  set(DELAYLMI_LIGHT_OPTIMIZATION "")
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
# Eigen's dense products and triangular solves go through OpenBLAS (runtime-dispatched SIMD
# kernels, threads); Eigen alone compiles for baseline x86-64 only. Project-wide, so every
# translation unit instantiates Eigen the same way.
set(BLA_VENDOR OpenBLAS)
find_package(BLAS REQUIRED)
# Not in the sanitizer build: OpenBLAS's SIMD kernels read a few elements past the end of
# their operands (harmless in practice, but AddressSanitizer's guard pages turn it into a
# SEGV, seen in zgemv_n_HASWELL). The sanitizer build tests Eigen's own kernels instead.
if(NOT DELAYLMI_SANITIZE)
  add_compile_definitions(EIGEN_USE_BLAS)
endif()
# Static OpenBLAS and SuiteSparse, executables without PIE: start-up time. The dynamic OpenBLAS
# alone costs ≈ 5 ms per process here (relocating and copying its kernel tables: page faults),
# CHOLMOD's chain ≈ 2.5 ms more; `delaylmi --version` 16 → 6 ms, a small SDP (control1) 20 →
# 8 ms wall, measured with hyperfine. The same OpenBLAS build (the pthread variant the dynamic
# library also is), only linked differently. Falls back to dynamic linking if an archive is missing.
option(DELAYLMI_STATIC_DEPS "Link OpenBLAS and SuiteSparse (CHOLMOD, AMD, ...) statically" ON)
if(DELAYLMI_STATIC_DEPS)
  find_library(OPENBLAS_STATIC_LIBRARY NAMES libopenblas.a PATH_SUFFIXES openblas-pthread)
  find_library(GFORTRAN_LIBRARY NAMES libgfortran.so.5 gfortran)
  find_library(GOMP_LIBRARY NAMES libgomp.so.1 gomp)
  find_library(METIS_LIBRARY NAMES libmetis.so.5 metis)
  set(suitesparse_static "")
  set(suitesparse_missing "")
  foreach(name cholmod ccolamd camd colamd amd suitesparseconfig)
    find_library(SUITESPARSE_${name}_STATIC NAMES lib${name}.a)
    if(SUITESPARSE_${name}_STATIC)
      list(APPEND suitesparse_static ${SUITESPARSE_${name}_STATIC})
    else()
      list(APPEND suitesparse_missing lib${name}.a)
    endif()
  endforeach()
  if(OPENBLAS_STATIC_LIBRARY AND GFORTRAN_LIBRARY AND GOMP_LIBRARY AND METIS_LIBRARY
     AND NOT suitesparse_missing)
    find_package(Threads REQUIRED)
    set(BLAS_LIBRARIES ${OPENBLAS_STATIC_LIBRARY} ${GFORTRAN_LIBRARY} Threads::Threads m)
    # METIS (shared only in Debian) is not linked: external/metis_on_demand.cpp defines the two
    # entry points libcholmod.a calls and opens the library on the first call (start-up time).
    set(CHOLMOD_STATIC_LIBRARIES ${suitesparse_static} delaylmi_metis_on_demand ${GOMP_LIBRARY}
      ${BLAS_LIBRARIES})
    file(REAL_PATH "${METIS_LIBRARY}" DELAYLMI_METIS_LIBRARY)
    set(DELAYLMI_METIS_ON_DEMAND ON)
    string(APPEND CMAKE_EXE_LINKER_FLAGS " -no-pie")
    message(STATUS "delaylmi: OpenBLAS and SuiteSparse linked statically (${OPENBLAS_STATIC_LIBRARY})")
    # Outside the sanitizer build, also GCC's OpenMP runtime, zlib and (for the `delaylmi`
    # executable only: cli/CMakeLists.txt) libstdc++ and libgcc; with {fmt} and toml++ compiled
    # in (external/), the run-time linker then loads only C libraries. Not in the sanitizer build:
    # a static libstdc++ would hide operator new/delete from AddressSanitizer's interposition.
    if(NOT DELAYLMI_SANITIZE)
      execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libgomp.a
        OUTPUT_VARIABLE gomp_static OUTPUT_STRIP_TRAILING_WHITESPACE)
      if(IS_ABSOLUTE "${gomp_static}" AND EXISTS "${gomp_static}")
        list(TRANSFORM CHOLMOD_STATIC_LIBRARIES REPLACE "^${GOMP_LIBRARY}$" "${gomp_static}")
      endif()
      set(ZLIB_USE_STATIC_LIBS ON)
      set(DELAYLMI_STATIC_RUNTIME ON)
      message(STATUS "delaylmi: libstdc++, libgcc, libgomp (${gomp_static}) and zlib linked statically")
      # And the C library too, for the `delaylmi` executable (cli/CMakeLists.txt): a static
      # executable has no run-time linker to start (mapping and relocating libc and libm,
      # binding their symbols): truss1 138 → 91 page faults, the small SDPLIB subset's geomean
      # time ratio to csdp 0.53 → 0.43–0.45 (benchmarks/SDP_RESULTS.md, session 21).
      # A static process cannot load shared libraries (glibc's static dlopen maps a second C
      # library, uninitialised: NLopt and Ipopt crash in it), so the commands that may open
      # NLopt or Ipopt run in `delaylmi-nlp`, the same program linked dynamically. Needs the
      # static C library (libc6-dev) and libgfortran.a; else `delaylmi` stays dynamic.
      option(DELAYLMI_STATIC_EXECUTABLE "Link delaylmi fully statically (NLopt/Ipopt commands in delaylmi-nlp)" ON)
      if(DELAYLMI_STATIC_EXECUTABLE)
        execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libgfortran.a
          OUTPUT_VARIABLE gfortran_static OUTPUT_STRIP_TRAILING_WHITESPACE)
        execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libquadmath.a
          OUTPUT_VARIABLE quadmath_static OUTPUT_STRIP_TRAILING_WHITESPACE)
        include(CheckCXXSourceCompiles)
        set(CMAKE_REQUIRED_LINK_OPTIONS -static)
        check_cxx_source_compiles("#include <cmath>\n#include <cstdio>\nint main(int c, char**) { std::printf(\"%g\", std::sin(c)); }"
          DELAYLMI_CAN_LINK_STATIC)
        unset(CMAKE_REQUIRED_LINK_OPTIONS)
        if(DELAYLMI_CAN_LINK_STATIC AND IS_ABSOLUTE "${gfortran_static}" AND EXISTS "${gfortran_static}")
          set(gfortran_archives ${gfortran_static})
          if(IS_ABSOLUTE "${quadmath_static}" AND EXISTS "${quadmath_static}")
            list(APPEND gfortran_archives ${quadmath_static})
          endif()
          list(TRANSFORM BLAS_LIBRARIES REPLACE "^${GFORTRAN_LIBRARY}$" "${gfortran_archives}")
          list(TRANSFORM CHOLMOD_STATIC_LIBRARIES REPLACE "^${GFORTRAN_LIBRARY}$" "${gfortran_archives}")
          set(DELAYLMI_STATIC_PROGRAM ON)
          message(STATUS "delaylmi: the executable linked fully statically; NLopt/Ipopt commands in delaylmi-nlp")
        else()
          message(STATUS "delaylmi: no static C library or libgfortran.a (${gfortran_static}); delaylmi links libc dynamically")
        endif()
      endif()
      # The functions a small run executes placed together (cli/CMakeLists.txt): the
      # `delaylmi` executable is linked by lld with cli/hot_functions.txt as symbol ordering
      # file, and our code is compiled one section per function so that lld can move it
      # function by function. Placement only: the same instructions, the same results.
      option(DELAYLMI_HOT_TEXT "Link delaylmi with lld, small runs' functions placed together" ON)
      if(DELAYLMI_HOT_TEXT)
        include(CheckLinkerFlag)
        check_linker_flag(CXX "-fuse-ld=lld" DELAYLMI_HAVE_LLD)
        if(DELAYLMI_HAVE_LLD)
          add_compile_options(-ffunction-sections)
          set(DELAYLMI_HOT_TEXT_ORDERED ON)
          message(STATUS "delaylmi: hot code ordered (lld, cli/hot_functions.txt)")
        else()
          message(STATUS "delaylmi: lld not found; the executable's code is not reordered")
        endif()
      endif()
    endif()
  else()
    message(STATUS "delaylmi: static OpenBLAS/SuiteSparse not found (${suitesparse_missing}"
      " openblas=${OPENBLAS_STATIC_LIBRARY} gfortran=${GFORTRAN_LIBRARY} gomp=${GOMP_LIBRARY}"
      " metis=${METIS_LIBRARY}); linking them dynamically")
  endif()
endif()
link_libraries(${BLAS_LIBRARIES})
find_package(CHOLMOD REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(NLopt REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

add_subdirectory(external)

add_subdirectory(sdp)
add_subdirectory(lmi)
add_subdirectory(analysis)
add_subdirectory(problems)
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
