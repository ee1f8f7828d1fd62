# Fuzz targets (issue 7). The targets' bodies (fuzz_targets.cpp) always build and replay
# the checked-in corpus in the default suite; with BUBBLES_FUZZ=ON (clang: libFuzzer and
# ASan) they also become libFuzzer executables:
#   cmake -S . -B build-fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DBUBBLES_FUZZ=ON
#   ninja -C build-fuzz fuzz_scene_parser fuzz_cache_reader
#   build-fuzz/tests/fuzz/fuzz_scene_parser -max_total_time=600 NEW_CORPUS tests/fuzz/corpus/scene
bubbles_library(bubbles_fuzz_targets SOURCES fuzz_targets.cpp DEPS bubbles_scene bubbles_io)
bubbles_test(fuzz_corpus_test LABELS unit SOURCES corpus_replay_test.cpp DEPS bubbles_fuzz_targets)

if(BUBBLES_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "BUBBLES_FUZZ=ON needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  foreach(target scene_parser cache_reader)
    add_executable(fuzz_${target} fuzz_main.cpp)
    target_compile_definitions(fuzz_${target} PRIVATE BUBBLES_FUZZ_TARGET=${target}_one)
    target_link_libraries(fuzz_${target} PRIVATE bubbles_fuzz_targets bubbles_warnings)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
