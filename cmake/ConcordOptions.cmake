# Compiler settings shared by every concord target, applied through concord_target_defaults().
# Warnings are on and must stay clean for our own code; third-party headers are SYSTEM includes.

add_library(concord_build_options INTERFACE)
target_compile_options(concord_build_options INTERFACE -Wall -Wextra -Wpedantic)
# concord never reads errno from math functions; without this flag GCC cannot vectorise loops
# that call sqrt (the invariants' pair tests). IEEE results are unchanged.
target_compile_options(concord_build_options INTERFACE -fno-math-errno)
if(CONCORD_SANITIZE)
  target_compile_options(concord_build_options INTERFACE
    -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(concord_build_options INTERFACE -fsanitize=address,undefined)
endif()

# Gives a concord target its warnings/sanitizer flags without exporting them to consumers.
function(concord_target_defaults target)
  target_link_libraries(${target} PRIVATE $<BUILD_INTERFACE:concord_build_options>)
endfunction()
