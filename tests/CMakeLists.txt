find_package(GTest REQUIRED)
include(GoogleTest)

# bubbles_test(NAME LABELS l1 [l2] SOURCES ... DEPS ...): one GoogleTest executable whose
# tests are registered with CTest one by one, with one label (unit, render, validation, slow).
function(bubbles_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "LABELS;SOURCES;DEPS" ${ARGN})
  # gtest_discover_tests flattens a list inside PROPERTIES, so only the first of several
  # labels would reach CTest (a "slow" second label would be lost): one label per test.
  list(LENGTH ARG_LABELS n_labels)
  if(NOT n_labels EQUAL 1)
    message(FATAL_ERROR "bubbles_test(${name}): give exactly one label (unit, render, validation or slow), "
                        "got '${ARG_LABELS}'")
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 600)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main bubbles_warnings)
  target_compile_definitions(${name} PRIVATE BUBBLES_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             BUBBLES_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT})
endfunction()

add_subdirectory(core)
add_subdirectory(grid)
add_subdirectory(levelset)
add_subdirectory(sph)
add_subdirectory(scene)
add_subdirectory(io)
add_subdirectory(solver)
add_subdirectory(validation)
add_subdirectory(app)
add_subdirectory(fuzz)
if(BUBBLES_ENABLE_VULKAN)
  add_subdirectory(vulkan)
endif()
if(BUBBLES_ENABLE_EMBREE)
  add_subdirectory(render)
endif()
add_subdirectory(preview)
