# Warnings for the project's own targets (not for third-party headers, which are SYSTEM).
function(gts_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wno-deprecated-declarations)
endfunction()
