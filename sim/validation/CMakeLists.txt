set(validation_sources options.cpp registry.cpp grid_cases.cpp levelset_cases.cpp two_phase_cases.cpp)
bubbles_library(bubbles_validation
  SOURCES ${validation_sources}
  DEPS bubbles_solver bubbles_levelset nlohmann_json::nlohmann_json)
