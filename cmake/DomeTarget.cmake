# Warnings (errors in our own code) and the optional sanitizers, applied per
# target so that third-party headers keep their own flags.
function(dome_target_options target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Werror)
  if(DOME_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

# Libraries link the sanitizer runtime only through their consumers, so every
# executable must be built with dome_target_options as well.
