# One interface target carries the project's warning and sanitizer flags; every
# bubbles target links it, so the flags are stated once.
add_library(bubbles_warnings INTERFACE)
target_compile_options(bubbles_warnings INTERFACE -Wall -Wextra -Wpedantic
                       $<$<CXX_COMPILER_ID:GNU>:-Wshadow=local> $<$<CXX_COMPILER_ID:Clang>:-Wshadow>)
if(BUBBLES_SANITIZE)
  target_compile_options(bubbles_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(bubbles_warnings INTERFACE -fsanitize=address,undefined)
endif()
if(BUBBLES_FUZZ)
  # Coverage instrumentation for libFuzzer in every library, ASan throughout; the fuzz
  # executables add -fsanitize=fuzzer (tests/fuzz/CMakeLists.txt).
  target_compile_options(bubbles_warnings INTERFACE -fsanitize=fuzzer-no-link,address -fno-omit-frame-pointer)
  target_link_options(bubbles_warnings INTERFACE -fsanitize=address)
endif()

# bubbles_library(NAME SOURCES ... DEPS ...): a static library of one sim/ family.
function(bubbles_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SOURCES})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${ARG_DEPS} PRIVATE bubbles_warnings)
endfunction()
