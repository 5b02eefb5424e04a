# Strict warnings, as errors, for the project's own targets (Eigen comes in as a system include).
function(pickplace_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wsign-conversion -Wnon-virtual-dtor -Werror)
endfunction()
