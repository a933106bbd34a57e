# bdd_hundredths(out x100): formats a count kept in hundredths (integer CMake arithmetic) as "a.bc".
# Shared by the host (callgrind) and the firmware (QEMU) instruction-count scripts.
function(bdd_hundredths out x100)
  math(EXPR whole "${x100} / 100")
  math(EXPR frac "${x100} % 100")
  if(frac LESS 10)
    set(frac "0${frac}")
  endif()
  set(${out} "${whole}.${frac}" PARENT_SCOPE)
endfunction()
