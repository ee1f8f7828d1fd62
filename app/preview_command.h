#pragma once
/// `bubbles preview SCENE|DIR`: a fast headless rasterised preview (OSMesa) of a scene's
/// still frame or of a run folder's cached frames: PNG sequence, plus an mp4 when ffmpeg
/// exists.
#include <optional>
#include <string>
#include "app/cli_args.h"

namespace bubbles {

/// Flags of `bubbles preview`.
struct PreviewCommandOptions {
  std::string input;                 ///< scene file or run folder
  std::string out_dir = "preview";   ///< gets NNNN.png (and preview.mp4)
  std::optional<FrameRange> frames;  ///< run folder: frames to draw (default all cached)
  std::optional<int> width, height;  ///< override the scene camera's image size
  bool mp4 = true;                   ///< encode preview.mp4 with ffmpeg when it exists
  bool quiet = false;
};

/// Draws the frames of `o.input` into o.out_dir.
void run_preview(const PreviewCommandOptions& o);

}  // namespace bubbles
