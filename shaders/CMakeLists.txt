# Compute shaders: every shaders/<family>/<name>.comp is compiled by glslc at build time
# and embedded in bubbles_spirv (sim/vulkan/spirv_registry.h looks them up by <name>).
# Shared declarations live in shaders/layout.h (and the family headers it includes),
# which C++ includes too; glslc's depfiles make a header edit recompile its shaders.
# Only the families being built (BUBBLES_VULKAN_FAMILIES) contribute shaders.
file(GLOB BUBBLES_SHADER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/common/*.comp)
foreach(family ${BUBBLES_VULKAN_FAMILIES})
  file(GLOB family_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${family}/*.comp)
  list(APPEND BUBBLES_SHADER_SOURCES ${family_sources})
endforeach()
set(names "")
set(spvs "")
foreach(src ${BUBBLES_SHADER_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  if(name IN_LIST names)
    message(FATAL_ERROR "two compute shaders are named '${name}': names must be unique across shaders/")
  endif()
  set(spv ${CMAKE_CURRENT_BINARY_DIR}/spv/${name}.spv)
  add_custom_command(
    OUTPUT ${spv}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/spv
    COMMAND ${BUBBLES_GLSLC} --target-env=vulkan1.1 -O -Werror -I ${CMAKE_CURRENT_SOURCE_DIR}
            -MD -MF ${spv}.d -o ${spv} ${src}
    DEPENDS ${src}
    DEPFILE ${spv}.d
    COMMENT "glslc ${name}.comp"
    VERBATIM)
  list(APPEND names ${name})
  list(APPEND spvs ${spv})
endforeach()
set(embedded ${CMAKE_CURRENT_BINARY_DIR}/spirv_embedded.cpp)
add_custom_command(
  OUTPUT ${embedded}
  COMMAND ${CMAKE_COMMAND} "-DOUT=${embedded}" "-DNAMES=${names}" "-DFILES=${spvs}"
          -P ${PROJECT_SOURCE_DIR}/cmake/EmbedSpirv.cmake
  DEPENDS ${spvs} ${PROJECT_SOURCE_DIR}/cmake/EmbedSpirv.cmake
  COMMENT "embedding ${CMAKE_CURRENT_LIST_DIR} SPIR-V"
  VERBATIM)
add_library(bubbles_spirv STATIC ${embedded})
target_include_directories(bubbles_spirv PUBLIC ${PROJECT_SOURCE_DIR})
