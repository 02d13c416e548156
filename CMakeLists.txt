cmake_minimum_required(VERSION 3.22)
# C is enabled on purpose: PCL's CMake config on Debian bookworm probes MPI through C.
project(concord VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(CONCORD_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CONCORD_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(CONCORD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CONCORD_POPCNT "Use the x86 POPCNT instruction when the build machine runs it" ON)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
include(GNUInstallDirs)
include(cmake/ConcordOptions.cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(Boost 1.71 REQUIRED)  # Boost.Graph is header-only for what concord uses
find_package(Ceres 2.0 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PCL 1.10 REQUIRED COMPONENTS common io kdtree registration)

add_subdirectory(src)
add_subdirectory(solvers)
add_subdirectory(problems)
add_subdirectory(src/cli)

if(CONCORD_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CONCORD_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()

# --- install / export: find_package(concord) + concord::core from outside --------------------
include(CMakePackageConfigHelpers)
install(EXPORT concordTargets NAMESPACE concord:: FILE concordTargets.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/concord)
configure_package_config_file(cmake/concordConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/concordConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/concord)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/concordConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/concordConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/concordConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/concord)
