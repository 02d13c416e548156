# A minimal outside project: proves an installed concord is usable through find_package.
cmake_minimum_required(VERSION 3.22)
project(concord_consumer LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(concord REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE concord::core concord::solvers)
