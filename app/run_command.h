#pragma once
/// `bubbles run` / `bubbles simulate`: scene -> frames on disk.
#include <optional>
#include <string>
#include "app/cli_args.h"

namespace bubbles {

/// Flags of `run` and `simulate`.
struct RunOptions {
  std::string scene_path;             ///< empty: the built-in default scene
  std::string out_dir = "out";        ///< DIR: gets cache/, stats.jsonl, run.json
  std::optional<FrameRange> frames;   ///< frames to write; default 1..scene frames
  std::string device = "auto";        ///< auto | cpu | vulkan, resolved by sim/backend
  bool quiet = false;                 ///< no progress lines
  bool render_frames = false;         ///< `run`: render each written frame when the scene has [render]
  bool resume = false;                ///< continue DIR from its latest checkpoint
  bool exr = true;                    ///< `run`: also write the linear EXR with AOVs beside each PNG
  std::string version;                ///< bubbles version written into outputs
};

/// Simulates frames 1..last, writing DIR/cache/NNNN.vdb for frames first..last (and,
/// with render_frames and a scene with render sections, DIR/frames/NNNN.png + .exr),
/// one DIR/stats.jsonl line per simulated frame and DIR/run.json after each frame
/// (status "running", then "done" or "failed"). Every file is written atomically when
/// its frame is done, so after a failure the last good frame is on disk.
/// Every output.checkpoint_every frames the full solver state goes to
/// DIR/checkpoint/NNNN.ckpt (written atomically; the older one is then removed). With
/// `resume`, DIR/run.json must name the same scene (hash), the latest checkpoint is
/// loaded and the run continues after its frame (from frame 1 when DIR has none); on
/// the CPU backend the output is then bit-identical to an uninterrupted run's.
/// Throws InputError (bad scene/flags, a run folder of another scene, a corrupt
/// checkpoint), NumericalError (solver blew up), WriteError.
void run_simulation(const RunOptions& options);

}  // namespace bubbles
