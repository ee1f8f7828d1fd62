#include <sstream>
#include "sim/scene/memory_estimate.h"
#include "sim/scene/scene_loader.h"
#include "sim/scene/scene_schema.h"

namespace bubbles {

namespace {

std::string cell(std::string t) {
  // Markdown table cell: escape the column separator.
  std::string out;
  for (char c : t) {
    if (c == '|') out += "\\|";
    else out += c;
  }
  return out;
}

void section_table(std::ostringstream& md, const SectionSpec& s) {
  md << "## " << (s.array ? "[[" + s.name + "]]" : "[" + s.name + "]");
  if (s.required) md << " (required)";
  md << "\n\n" << s.summary << "\n\n";
  md << "| key | type | unit | default | allowed | description |\n";
  md << "|---|---|---|---|---|---|\n";
  for (const KeySpec& k : s.keys)
    md << "| `" << k.name << "` | " << cell(type_text(k)) << " | " << (k.unit.empty() ? "-" : cell(k.unit)) << " | "
       << cell(default_text(k)) << " | " << cell(allowed_text(k)) << " | " << cell(k.description) << " |\n";
  md << "\n";
}

}  // namespace

std::string scene_reference_markdown() {
  std::ostringstream md;
  md << "# Scene files\n\n"
        "<!-- Generated from the loader's schema (sim/scene/scene_schema.cpp); do not edit by hand.\n"
        "     Regenerate: cmake --build BUILD --target bubbles_scene_doc &&\n"
        "                 BUILD/sim/scene/bubbles_scene_doc > docs/scenes.md -->\n\n"
        "A scene is a TOML file in SI units (m, s, kg). `bubbles run` without a scene runs the\n"
        "built-in default scene (listed at the end). The tables below are printed from the same\n"
        "table the loader validates against, so they list exactly what the loader accepts.\n\n"
        "## Rules\n\n"
        "- Every key is validated once, at load. An error names the file, the line, the dotted key\n"
        "  (`solver.cfl`, `water[2].radius`; arrays of tables count from 0) and the allowed range,\n"
        "  and the command exits with code 2.\n"
        "- Unknown tables and keys are errors, with a suggestion when a known name is close.\n"
        "- Where a float is expected an integer is accepted. `nan` is never accepted; `inf` only\n"
        "  where the allowed range says so.\n"
        "- `[x, y, z]` is an array of exactly three numbers.\n"
        "- Tables may come in any order. Only [domain] is required, and the scene needs at least\n"
        "  one [[water]] or [[source]].\n\n";

  for (const SectionSpec& s : scene_schema()) {
    section_table(md, s);
    if (s.name == "domain.walls")
      md << "Also accepted inline: `walls = { x_max = \"open\", y_max = \"closed\" }` inside [domain].\n\n";
    if (s.name == "water")
      md << "A shape is a box (`min`, `max`), a sphere (`center`, `radius`) or a capsule (`a`, `b`,\n"
            "`radius`: all points within `radius` of the segment a-b). Keys of another kind are errors.\n"
            "[[air]], [[source]] and [[obstacle]] use the same shape keys.\n\n";
  }

  md << "## Grid\n\n"
        "- dx = (max.x - min.x) / cells; ny = round((max.y - min.y) / dx); nz = round((max.z - min.z) / dx).\n"
        "  When (max.y - min.y) / dx or (max.z - min.z) / dx is more than 1e-3 from an integer, the\n"
        "  loader rejects the scene and names the nearest valid max.\n"
        "- With `slab = true`: nz = 1 and the z range becomes [c - dx/2, c + dx/2], c = (min.z + max.z) / 2.\n"
        "  Shapes must overlap that slab; the z walls must be solid (\"closed\" or \"no-slip\").\n"
        "- At most 2^31 - 1 cells.\n\n";

  md << "## Memory\n\n"
        "Before anything is allocated the loader estimates the run's peak memory and rejects the\n"
        "scene, naming the largest `domain.cells` that fits, when the estimate exceeds "
     << int(kMemoryFraction * 100)
     << "% of the\n"
        "machine's physical memory (sysconf(_SC_PHYS_PAGES) * page size). With N = nx * ny * nz:\n\n"
        "    grid      = "
     << kFloatsPerCell
     << " floats * 4 B * N\n"
        "    multigrid = grid / 7\n"
        "    band      = min(N, "
     << 2 * kBandHalfWidth
     << " * 2 * (nx*ny + ny*nz + nz*nx))\n"
        "    particles = 2 * pls_particles_per_cell * band * "
     << kBytesPerParticle
     << " B   (0 when particle_level_set = false)\n"
        "\n"
        "What the two-phase model, the viscosity solve and surface tension add, with\n"
        "F = (nx+1)*ny*nz + nx*(ny+1)*nz + nx*ny*(nz+1) faces,\n"
        "E = nx*(ny+1)*(nz+1) + (nx+1)*ny*(nz+1) + (nx+1)*(ny+1)*nz edges and\n"
        "P = the padded cells (nx_l+2)*(ny_l+2)*(nz_l+2) summed over the multigrid levels (each level\n"
        "halves every axis longer than one cell, rounding up, while some axis exceeds "
     << kMultigridCoarsestMaxDim
     << " cells):\n\n"
        "    two_phase    = "
     << kCoefficientsPerPaddedCell
     << " floats * 4 B * P          (model = \"two-phase\": per-face projection coefficients)\n"
        "    face_density = 4 B * F                     (two-phase or viscosity solve on)\n"
        "    viscosity    = 4 B * ("
     << kViscosityFaceArrays
     << " * F + N + E)       (viscosity solve on: CG scratch, cell and edge viscosities)\n"
        "    curvature    = 4 B * N                     (surface_tension > 0: curvature per cell)\n"
        "    total        = grid + multigrid + particles + two_phase + face_density + viscosity\n"
        "                   + curvature\n\n"
        "The viscosity solve is on when viscosity > 0, or with the two-phase model when\n"
        "air_viscosity > 0.\n\n";

  md << "## Identity\n\n"
        "`Scene::hash` is the FNV-1a 64-bit hash of the file text, in hex: the cache identity.\n"
        "The scene's name is [scene] name, else the file name without extension.\n\n";

  md << "## Built-in default scene (scenes/default.toml)\n\n```toml\n" << builtin_default_scene_text();
  if (!builtin_default_scene_text().empty() && builtin_default_scene_text().back() != '\n') md << "\n";
  md << "```\n";
  return md.str();
}

}  // namespace bubbles
