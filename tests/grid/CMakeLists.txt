# Pressure projection and its multigrid preconditioner.
bubbles_test(test_pressure LABELS unit SOURCES test_pressure.cpp DEPS bubbles_pressure)
bubbles_test(test_pressure_slow LABELS slow SOURCES test_pressure_slow.cpp DEPS bubbles_pressure)
# Implicit viscosity: operator symmetry and positivity, analytic shear flows.
bubbles_test(test_viscosity LABELS unit SOURCES test_viscosity.cpp DEPS bubbles_viscosity)
# Two-phase projection: variable density, density jump and surface tension.
bubbles_test(test_two_phase_projection LABELS unit SOURCES test_two_phase_projection.cpp DEPS bubbles_pressure)
