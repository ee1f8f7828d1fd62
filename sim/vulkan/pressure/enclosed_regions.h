#pragma once
/// PressureProjection::pin_enclosed_regions on the host, for both device projections
/// (free surface and two-phase): rare (water that no air reaches: a closed full tank, a
/// sealed pocket), so the CPU's exact serial flood fill is run on read-back copies.
#include "sim/grid/multigrid.h"
#include "sim/vulkan/pressure/device_multigrid.h"
#include "sim/vulkan/vulkan_context.h"

namespace bubbles::gpu {

/// Submits `s`, reads the cell kinds and the right-hand side r (doubles, padded layout l),
/// and, as the CPU does, pins every water region no air or open ghost reaches: the
/// region's mean is removed from r, its first cell in row order becomes the gauge
/// (kind PINNED, fine-level type Dirichlet, diagonal 0) and the rest of the region is
/// labelled with the region's index (label: int32 per padded cell, -1 elsewhere).
/// Uploads what changed and returns the number of regions.
int pin_enclosed_regions_on_host(Stream& s, const PaddedLayout& l, Buffer& kind, Buffer& r, DeviceLevel& fine,
                                 Buffer& label);

}  // namespace bubbles::gpu
