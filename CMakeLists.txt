cmake_minimum_required(VERSION 3.22)
project(bubbles VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the solver is useless at -O0 and every timing we publish is Release.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(BUBBLES_ENABLE_VULKAN "Vulkan compute backend (shaders/, sim/vulkan/)" ON)
option(BUBBLES_ENABLE_EMBREE "Embree renderer (render/)" ON)
set(BUBBLES_VULKAN_FAMILIES "grid;pressure;levelset;sph" CACHE STRING
    "Vulkan kernel families built (sim/vulkan/<family>); the step runs the others on the host")
option(BUBBLES_ENABLE_OPENVDB "OpenVDB caches" ON)
option(BUBBLES_ENABLE_OSMESA "OSMesa headless preview (`bubbles preview`); OFF: built only if OSMesa is found" ON)
option(BUBBLES_BUILD_TESTS "Build the GoogleTest suite" ON)
option(BUBBLES_BUILD_BENCHMARKS "Build Google Benchmark targets" ON)
option(BUBBLES_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(BUBBLES_FUZZ "libFuzzer targets for the scene parser and the cache reader (clang; tests/fuzz)" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(BubblesWarnings)

find_package(TBB REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
if(BUBBLES_ENABLE_VULKAN)
  find_package(Vulkan QUIET COMPONENTS glslc)
  find_program(BUBBLES_GLSLC NAMES glslc HINTS ${Vulkan_GLSLC_EXECUTABLE})
  if(NOT Vulkan_FOUND OR NOT BUBBLES_GLSLC)
    message(FATAL_ERROR "BUBBLES_ENABLE_VULKAN needs the Vulkan headers/loader and glslc "
                        "(Debian: libvulkan-dev glslc; ./setup.sh installs them), or -DBUBBLES_ENABLE_VULKAN=OFF")
  endif()
  add_subdirectory(shaders)
endif()

add_subdirectory(sim)
if(BUBBLES_ENABLE_EMBREE)
  add_subdirectory(render)
endif()
add_subdirectory(app)

if(BUBBLES_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
