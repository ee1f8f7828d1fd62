#pragma once
/// Validation cases of the renderer, registered beside sim/'s (sim/validation/validation.h)
/// by the `bubbles validate` command.
#include <vector>
#include <nlohmann/json.hpp>
#include "sim/validation/validation.h"

namespace bubbles::render {

/// `render-csg`: a water sphere (analytic level set sampled on a grid) minus overlapping,
/// surface-crossing and isolated bubbles, rendered by EmbreeCsgScene; depth and mask of
/// every pixel compared with an analytic ray/CSG computation done independently (exact
/// sphere intervals). Fields (docs/validation-cases.md): depth_rel_error_p999, depth_rel_error_max,
/// mask_mismatch_fraction, mask_mismatch_off_silhouette, pixels, seconds; options res
/// (grid cells across the domain), width, height, interp (tricubic | trilinear).
nlohmann::json run_render_csg(const ValidateOptions& o);

/// The renderer's cases, in a fixed order.
const std::vector<ValidationCase>& render_validation_cases();

}  // namespace bubbles::render
