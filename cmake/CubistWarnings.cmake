# Warnings are errors in project code (never in third-party headers, which are SYSTEM).
# -Wnull-dereference is left out: GCC 12 reports false positives inside libstdc++ streams at -O3.
function(cubist_target_warnings target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast -Wcast-align
    -Wunused -Woverloaded-virtual -Wdouble-promotion -Wformat=2
    -Wimplicit-fallthrough -Werror)
endfunction()
