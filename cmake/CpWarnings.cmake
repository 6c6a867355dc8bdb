# Warnings in one place. cp_warnings(<target>) applies them to project code;
# generated sources (lcm-gen, idlc) are compiled without them, since lcm-gen's
# C output trips -Wformat and -Wpedantic.
set(CP_C_WARNINGS -Wall -Wextra -Wconversion -Wshadow -Wstrict-prototypes
    -Wmissing-prototypes -Wpointer-arith -Wcast-qual -Wwrite-strings -Wundef
    -Wformat=2 -Wvla -Wdouble-promotion)
set(CP_CXX_WARNINGS -Wall -Wextra -Wconversion -Wshadow -Wpointer-arith
    -Wcast-qual -Wundef -Wformat=2 -Wnon-virtual-dtor -Woverloaded-virtual)

function(cp_warnings target)
  target_compile_options(${target} PRIVATE
    $<$<COMPILE_LANGUAGE:C>:${CP_C_WARNINGS}>
    $<$<COMPILE_LANGUAGE:CXX>:${CP_CXX_WARNINGS}>)
  if(WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

if(SANITIZER)
  string(REPLACE "," ";" _san "${SANITIZER}")
  foreach(s ${_san})
    if(NOT s MATCHES "^(address|undefined|leak|thread)$")
      message(FATAL_ERROR "SANITIZER: unknown sanitizer '${s}' (address, undefined, leak, thread)")
    endif()
  endforeach()
  add_compile_options(-fsanitize=${SANITIZER} -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=${SANITIZER})
endif()
