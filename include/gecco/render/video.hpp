#pragma once
// A rendered trial written out: an H.264 MP4 through the ffmpeg program (raw RGB frames on its
// standard input), or one PNG per frame.
#include <filesystem>

#include "gecco/render/scene.hpp"

namespace gecco::render {

/// What was written.
struct VideoInfo {
  int frames = 0;
  int width = 0, height = 0;
  double fps = 0.0;
  double render_seconds = 0.0;  ///< wall time spent drawing (not encoding)
};

/// Checks that `file` can be created before any frame is drawn; throws gecco::Error naming it.
void checkWritable(const std::filesystem::path& file);

/// Renders every frame of `trace` and encodes them into `mp4` (H.264, yuv420p). Throws
/// gecco::Error naming the file when it cannot be written or ffmpeg is missing or fails; a file
/// left half-written is removed.
VideoInfo writeVideo(SceneRenderer& renderer, const eval::TrialTrace& trace, const std::filesystem::path& mp4);

/// Renders every frame as `dir`/frame_00000.png, ... (the folder is created). Throws gecco::Error
/// naming the folder or file that cannot be written.
VideoInfo writeFrames(SceneRenderer& renderer, const eval::TrialTrace& trace, const std::filesystem::path& dir);

}  // namespace gecco::render
