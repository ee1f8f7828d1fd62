set(validation_sources options.cpp registry.cpp grid_cases.cpp levelset_cases.cpp two_phase_cases.cpp bubble_cases.cpp stress_cases.cpp parity_case.cpp)
bubbles_library(bubbles_validation
  SOURCES ${validation_sources}
  DEPS bubbles_solver bubbles_levelset bubbles_sph nlohmann_json::nlohmann_json)
target_compile_definitions(bubbles_validation PRIVATE BUBBLES_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
