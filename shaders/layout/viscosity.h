#ifndef BUBBLES_SHADERS_LAYOUT_VISCOSITY_H
#define BUBBLES_SHADERS_LAYOUT_VISCOSITY_H
/// Host/device layout of the implicit viscosity solve (shaders/grid/grid_visc_*.comp,
/// sim/vulkan/grid/device_viscosity.h; included by shaders/layout.h, same rules).
/// Face vectors are stacked: the x, y and z face arrays (each x-fastest, face_res(a))
/// one after another, x faces from 0, y faces from off1, z faces from off2, total faces in
/// all; edge arrays likewise (xy, xz, yz edges, sizes res + o_a + o_b). Doubles cross as
/// two uints (lo, hi words; GLSL packDouble2x32).
#ifdef __cplusplus
namespace bubbles::gpu {
#endif

/// Push constants of every viscosity kernel.
struct GpuViscosity {
  int nx, ny, nz;   ///< cells
  float dx;         ///< cell size (m)
  GpuWalls walls;   ///< domain walls (BUBBLES_WALL_*)
  uint off1, off2;  ///< first y face and first z face in the stacked face vector
  uint total;       ///< faces (grid_visc_*) or cells (grid_visc_cell_mu) or edges (grid_visc_edge_mu)
  uint groups;      ///< workgroups of a reducing dispatch (faces / BUBBLES_VISC_CHUNK): the partial-slot stride
  uint inv_dt_lo, inv_dt_hi;  ///< 1 / dt (1/s), double
  uint s_lo, s_hi;  ///< a double scalar: rz (update), beta (direction)
  float a, b;       ///< liquid and gas values (cell_mu: Pa s; face_density: kg/m^3)
  uint slot;        ///< reduce_final: status element written
  uint flags;       ///< reduce_final: BUBBLES_VISC_REDUCE_*
  uint eoff1, eoff2;  ///< first xz edge and first yz edge in the stacked edge vector
};
#define BUBBLES_GPU_VISCOSITY_BYTES 96
BUBBLES_GPU_ASSERT_SIZE(GpuViscosity, BUBBLES_GPU_VISCOSITY_BYTES)
BUBBLES_GPU_ASSERT_OFFSET(GpuViscosity, walls, 16)
BUBBLES_GPU_ASSERT_OFFSET(GpuViscosity, off1, 40)
BUBBLES_GPU_ASSERT_OFFSET(GpuViscosity, inv_dt_lo, 56)
BUBBLES_GPU_ASSERT_OFFSET(GpuViscosity, a, 72)
BUBBLES_GPU_ASSERT_OFFSET(GpuViscosity, flags, 84)
BUBBLES_GPU_ASSERT_OFFSET(GpuViscosity, eoff2, 92)

/// grid_visc_reduce_final flags: the sum of the partials (fixed tree), or their NaN-sticky
/// max; from the first or the second slot of the group partials (each kernel that reduces
/// writes two doubles per workgroup: slot 0 at partial[group], slot 1 at
/// partial[groups + group]).
#define BUBBLES_VISC_REDUCE_SUM 0u
#define BUBBLES_VISC_REDUCE_MAX 1u
#define BUBBLES_VISC_REDUCE_SLOT1 2u

/// Faces one workgroup of a reducing viscosity kernel handles (BUBBLES_LOCAL_1D threads,
/// each BUBBLES_VISC_CHUNK / BUBBLES_LOCAL_1D faces in a fixed strided order), so the
/// workgroup tree (barriers) runs once per chunk rather than once per 256 faces.
#define BUBBLES_VISC_CHUNK 4096

/// Elements of the solve's status block (doubles), read back by the host.
#define BUBBLES_VISC_BMAX 0  ///< ||b||_inf
#define BUBBLES_VISC_RMAX 1  ///< ||r||_inf
#define BUBBLES_VISC_RZ 2    ///< <r, D^-1 r>
#define BUBBLES_VISC_PAP 3   ///< <p, A p>
#define BUBBLES_VISC_SLOTS 4

#ifdef __cplusplus
}  // namespace bubbles::gpu
#endif
#endif
