bubbles_test(test_advection LABELS unit SOURCES test_advection.cpp DEPS bubbles_validation)
bubbles_test(test_simulation LABELS unit SOURCES test_simulation.cpp DEPS bubbles_validation)
bubbles_test(test_two_phase LABELS unit SOURCES test_two_phase.cpp DEPS bubbles_validation)
bubbles_test(test_two_phase_slow LABELS slow SOURCES test_two_phase_slow.cpp DEPS bubbles_solver bubbles_scene)
