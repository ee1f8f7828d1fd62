# The `bubbles` command. Thin: CLI11 parsing here, all work in sim/ and render/.
# bubbles_cli_args has no sim/ dependencies beyond core, so its unit tests build alone.
add_library(bubbles_cli_args STATIC cli_args.cpp progress.cpp shell.cpp)
target_include_directories(bubbles_cli_args PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(bubbles_cli_args PUBLIC bubbles_core PRIVATE bubbles_warnings)

if(NOT BUBBLES_ENABLE_EMBREE)
  message(FATAL_ERROR "BUBBLES_ENABLE_EMBREE=OFF is not supported yet: `bubbles render`, `run` and `lookdev` need "
                      "the Embree renderer (Debian: libembree-dev libopenexr-dev libstb-dev)")
endif()
# The plan, runner and writers of `validate --all` (the report); no solver dependencies, so
# its unit test builds alone (the cases are handed in as a function).
add_library(bubbles_validation_report STATIC validation_report.cpp)
target_include_directories(bubbles_validation_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(bubbles_validation_report PUBLIC bubbles_core bubbles_cli_args nlohmann_json::nlohmann_json
                      PRIVATE bubbles_io bubbles_warnings)

add_library(bubbles_cli STATIC run_command.cpp render_command.cpp run_record.cpp run_summary.cpp validate_command.cpp bench_command.cpp
            info_command.cpp preview_command.cpp)
target_link_libraries(bubbles_cli PUBLIC bubbles_cli_args bubbles_validation_report bubbles_sim nlohmann_json::nlohmann_json
                      bubbles_render_scene bubbles_render_geometry bubbles_render_integrator bubbles_render_image
                      bubbles_render_lookdev bubbles_render_validation bubbles_render_bench
                      PRIVATE bubbles_warnings)

if(TARGET bubbles_render_preview)
  target_link_libraries(bubbles_cli PRIVATE bubbles_render_preview)
endif()

if(BUBBLES_ENABLE_VULKAN)
  # `bench kernels` times every kernel family that is built.
  foreach(family ${BUBBLES_VULKAN_FAMILIES})
    if(TARGET bubbles_vulkan_${family})
      target_link_libraries(bubbles_cli PRIVATE bubbles_vulkan_${family})
      string(TOUPPER ${family} F)
      target_compile_definitions(bubbles_cli PRIVATE BUBBLES_VK_${F}=1)
    endif()
  endforeach()
endif()

add_executable(bubbles main.cpp)
target_link_libraries(bubbles PRIVATE bubbles_cli CLI11::CLI11 bubbles_warnings)
target_compile_definitions(bubbles PRIVATE BUBBLES_VERSION="${PROJECT_VERSION}" BUBBLES_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
install(TARGETS bubbles RUNTIME DESTINATION bin)
