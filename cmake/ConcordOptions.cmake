# Compiler settings shared by every concord target, applied through concord_target_defaults().
# Warnings are on and must stay clean for our own code; third-party headers are SYSTEM includes.

add_library(concord_build_options INTERFACE)
target_compile_options(concord_build_options INTERFACE -Wall -Wextra -Wpedantic)
# concord never reads errno from math functions; without this flag GCC cannot vectorise loops
# that call sqrt (the invariants' pair tests). IEEE results are unchanged.
target_compile_options(concord_build_options INTERFACE -fno-math-errno)
# The clique solvers and the consistency graph count bits everywhere (degrees, densities,
# bounds); x86-64's baseline has no POPCNT instruction, so without -mpopcnt GCC calls libgcc's
# table-driven __popcountdi2 (18% of the greedy solver's time at N = 1000, docs/benchmarks.md).
# Every x86-64 CPU since 2008-2009 has POPCNT; the flag is used only when a program built with it
# runs on the build machine, so a build never produces code its own machine cannot execute.
if(CONCORD_POPCNT AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$")
  include(CheckCXXSourceRuns)
  set(CMAKE_REQUIRED_FLAGS -mpopcnt)
  check_cxx_source_runs("
    int main(int argc, char**) {
      volatile unsigned long long x = 0xF0F0ull * static_cast<unsigned long long>(argc);
      return __builtin_popcountll(x) == 8 ? 0 : 1;
    }" CONCORD_POPCNT_RUNS)
  unset(CMAKE_REQUIRED_FLAGS)
  if(CONCORD_POPCNT_RUNS)
    target_compile_options(concord_build_options INTERFACE -mpopcnt)
  endif()
endif()
if(CONCORD_SANITIZE)
  target_compile_options(concord_build_options INTERFACE
    -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(concord_build_options INTERFACE -fsanitize=address,undefined)
  # GCC 12's -Wmaybe-uninitialized misfires on instrumented code (std::variant moves inside
  # std::optional in io::Json, clean in the release build); the release build keeps the warning.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(concord_build_options INTERFACE -Wno-maybe-uninitialized)
  endif()
  # Lets time-budgeted tests scale their budgets for instrumented (slower) code.
  target_compile_definitions(concord_build_options INTERFACE CONCORD_SANITIZED=1)
endif()

# Gives a concord target its warnings/sanitizer flags without exporting them to consumers.
function(concord_target_defaults target)
  target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:concord_build_options>)
endfunction()

# Adds library concord_<name> (alias and exported name concord::<name>) from the given sources,
# with its public headers in <include_dir> (installed too) and concord's compile settings.
function(concord_add_library name include_dir)
  add_library(concord_${name} ${ARGN})
  add_library(concord::${name} ALIAS concord_${name})
  set_target_properties(concord_${name} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME concord_${name})
  target_include_directories(concord_${name} PUBLIC
    $<BUILD_INTERFACE:${include_dir}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  concord_target_defaults(concord_${name})
  install(TARGETS concord_${name} EXPORT concordTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  get_property(installed GLOBAL PROPERTY CONCORD_INSTALLED_INCLUDE_DIRS)
  if(NOT include_dir IN_LIST installed)  # core and io share include/
    install(DIRECTORY ${include_dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
    set_property(GLOBAL APPEND PROPERTY CONCORD_INSTALLED_INCLUDE_DIRS ${include_dir})
  endif()
endfunction()
