# Advection, extrapolation and forces on the MAC grid.
bubbles_library(bubbles_grid SOURCES advection.cpp extrapolation.cpp curvature.cpp DEPS bubbles_core)
# Pressure projection (multigrid-preconditioned CG, ghost-fluid free surface).
bubbles_library(bubbles_pressure SOURCES pressure_projection.cpp multigrid.cpp DEPS bubbles_grid)
# Implicit variable viscosity (stress form, CG with a Jacobi preconditioner).
bubbles_library(bubbles_viscosity SOURCES viscosity.cpp DEPS bubbles_grid bubbles_levelset)
