# A program outside the coscad tree that uses the installed package through
# the public API, <coscad/coscad.h> (docs/api.md):
#   cmake -S examples/downstream -B build-example -DCMAKE_PREFIX_PATH=PREFIX
#   cmake --build build-example && build-example/basic_rk45
cmake_minimum_required(VERSION 3.25)
project(coscad_downstream LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(coscad 0.2 CONFIG REQUIRED)

add_executable(basic_rk45 basic_rk45.cc)
target_link_libraries(basic_rk45 PRIVATE coscad::engine)
