#include "sim/validation/cases.h"
#include "sim/validation/validation.h"

namespace bubbles {

const std::vector<ValidationCase>& validation_cases() {
  static const std::vector<ValidationCase> cases = {
      {"zalesak", "Zalesak's slotted disk, one revolution (Enright et al. 2002): area loss and shape error",
       {"res", "method", "scheme", "cfl", "reinit", "ppc"}, &run_zalesak},
      {"deformation", "LeVeque's 3D deformation of a sphere, T = 3: volume loss at t = T",
       {"res", "method", "scheme", "cfl", "reinit", "ppc"}, &run_deformation},
      {"dambreak", "Martin & Moyce 1952 dam break: surge front against the experiment",
       {"res", "scheme", "time-shift"}, &run_dambreak},
      {"hydrostatic", "Water at rest in a tank for 1 s: spurious velocity and pressure error",
       {"res", "scheme"}, &run_hydrostatic},
      {"hysing", "Hysing et al. 2009 rising bubble (case 1: ratio 10, case 2: ratio 1000) against TP2D",
       {"case", "res", "scheme", "cfl", "method", "t-end", "trace"}, &run_hysing},
      {"still-column", "Flat water/air interface at rest (two-phase): spurious velocity after 1 s",
       {"ratio", "res", "tolerance", "t-end"}, &run_still_column},
      {"advection-order", "Measured convergence order of advection on a smooth rotating field",
       {"scheme", "res"}, &run_advection_order},
      {"terminal-velocity", "Single bubble rising in still water (two-way coupled) against Clift, Grace & Weber 1978",
       {"diameter-mm", "water", "radius-cells", "width-cells", "depth-cells", "coupling", "offset-cells"},
       &run_terminal_velocity},
      {"zigzag", "Bubble pair path with SPH vorticity confinement on vs off: lateral RMS and dominant frequency",
       {"diameter-mm", "radius-cells", "vorticity-fraction", "disturbance-fraction", "width-cells", "depth-cells",
        "max-dt", "release", "axis-angle-deg", "trace"},
       &run_zigzag},
      {"coupling-momentum", "Bubble momentum + grid exchange over 100 grid steps, gravity off: relative change",
       {"res", "steps", "layout"}, &run_coupling_momentum},
      {"stress", "Hard-case matrix (density ratio 1000, max CFL, crowded cell, corners, empty, full, cohesion, radii): "
                 "finite, energy, volume drift",
       {"case", "steps"}, &run_stress},
      {"parity", "The same scene stepped on the cpu and vulkan backends: max relative difference per field",
       {"scene", "steps"}, &run_parity},
  };
  return cases;
}

const ValidationCase* find_validation_case(const std::string& name) {
  for (const ValidationCase& c : validation_cases())
    if (c.name == name) return &c;
  return nullptr;
}

}  // namespace bubbles
