# Renderer tests, one folder per render/ family (label `render`; heavy ones also `slow`).
foreach(family image analytic geometry integrator scene lookdev validation bench)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${family}/CMakeLists.txt)
    add_subdirectory(${family})
  endif()
endforeach()
