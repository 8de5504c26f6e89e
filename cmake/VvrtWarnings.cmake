# High warnings on our own code (not on third-party headers, which are included as SYSTEM).
function(vvrt_target_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wconversion -Wshadow -Wpedantic)
endfunction()
