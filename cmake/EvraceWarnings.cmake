# evrace_warnings(target): the project's warning set, applied to our own code only
# (generated fastddsgen sources are compiled without it).
function(evrace_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual)
  if(EVRACE_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
