# A user's project: solve an SDPA sparse file with delaylmi's SDP solver, found as an installed
# CMake package.
cmake_minimum_required(VERSION 3.25)
project(solve_sdpa LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(delaylmi 0.2 REQUIRED)
add_executable(solve_sdpa solve_sdpa.cpp)
target_link_libraries(solve_sdpa PRIVATE delaylmi::sdp)
