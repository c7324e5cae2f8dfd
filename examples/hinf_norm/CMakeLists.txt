# A user's project: the H∞ norm of a state-space system through the bounded-real lemma, with
# delaylmi's LMI layer found as an installed CMake package.
cmake_minimum_required(VERSION 3.25)
project(hinf_norm LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(delaylmi 0.2 REQUIRED)
add_executable(hinf_norm hinf_norm.cpp)
target_link_libraries(hinf_norm PRIVATE delaylmi::lmi)
