# Strict warnings, applied per target. -ffp-contract=off keeps results
# bit-identical across builds and thread counts (no fused multiply-add
# reassociation); fast-math is never enabled.
function(fracmap_set_warnings target)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wsign-conversion
    -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Wunused
    -Woverloaded-virtual -Wnull-dereference -Wdouble-promotion
    -Wformat=2 -Wimplicit-fallthrough
    -ffp-contract=off -fno-fast-math)
  if(FRACMAP_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
