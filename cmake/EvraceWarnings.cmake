# evrace_warnings(target): the project's warning set, applied to our own code only
# (generated fastddsgen sources are compiled without it).
function(evrace_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
    -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual)
  if(EVRACE_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
    # GCC 12 at -O3 warns -Wrestrict inside libstdc++'s std::string operator+ (GCC bug 105329,
    # a false positive in the standard library's own code): keep it a warning, not an error.
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      target_compile_options(${target} PRIVATE -Wno-error=restrict)
    endif()
  endif()
endfunction()
