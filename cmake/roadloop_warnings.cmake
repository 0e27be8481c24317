# Warnings and sanitizers live on INTERFACE targets that each roadloop target links,
# never on global flags, so third-party headers and targets are left alone.
add_library(roadloop_warnings INTERFACE)
add_library(roadloop::warnings ALIAS roadloop_warnings)
target_compile_options(roadloop_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  -Wnon-virtual-dtor -Wold-style-cast -Woverloaded-virtual)

option(ROADLOOP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
add_library(roadloop_sanitizers INTERFACE)
add_library(roadloop::sanitizers ALIAS roadloop_sanitizers)
if(ROADLOOP_SANITIZE)
  target_compile_options(roadloop_sanitizers INTERFACE
    -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(roadloop_sanitizers INTERFACE -fsanitize=address,undefined)
endif()

# roadloop_target_defaults(NAME) links the interface targets every roadloop target uses.
function(roadloop_target_defaults target)
  target_link_libraries(${target} PRIVATE roadloop::warnings)
  target_link_libraries(${target} PUBLIC roadloop::sanitizers)
endfunction()
