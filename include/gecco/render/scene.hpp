#pragma once
// A recorded trial drawn in 3-D: the terrain's geometry, the robot posed from the trace (base pose
// and joint positions through the model's forward kinematics, so no engine is involved and drawing
// cannot change a trial), the current stage's contact targets as rings, the feet in contact marked,
// and an overlay with time, distance, stage and outcome.
//
// Drawn by Mesa's OpenGL offscreen (OSMesa, llvmpipe: no GPU and no display needed); the overlay's
// text by OpenCV. A renderer owns one GL context and is used from one thread.
#include <memory>
#include <string>

#include "gecco/eval/trace.hpp"
#include "gecco/robot/config.hpp"
#include "gecco/terrain/preview.hpp"
#include "gecco/terrain/terrain.hpp"

namespace gecco::render {

enum class Camera {
  Side,    ///< from the robot's right, level with the base and slightly above, following along the course
  Follow,  ///< behind the robot along the course heading, above it
  Top,     ///< straight down, the course running to the right
};

/// "side", "follow", "top"; throws gecco::Error naming the choices otherwise.
Camera parseCamera(const std::string& name);
const char* cameraName(Camera c);

struct RenderOptions {
  int width = 640;    ///< pixels (even: the H.264 encoder's chroma planes are half size)
  int height = 360;   ///< pixels (even)
  double fps = 30.0;  ///< frames per second of simulated time
  Camera camera = Camera::Side;
  /// Each frame is drawn this many times larger in each direction and shrunk (anti-aliasing).
  int supersample = 2;
  /// Seconds the last frame is repeated so that the outcome can be read (0: none).
  double hold_end = 1.0;
  bool overlay = true;
};

/// Throws gecco::Error naming the bad option (odd or non-positive size, fps outside (0, 240], ...).
void validate(const RenderOptions& o);

/// Frames of a trace: one at every 1/fps of simulated time from 0 to the last step, then hold_end.
int frameCount(const eval::TrialTrace& trace, const RenderOptions& o);

class SceneRenderer {
 public:
  /// Builds the terrain's and the robot's triangles once. `robot` must be the one the trace was
  /// recorded with (its feet and policy joint order); neither argument need outlive the renderer. Throws gecco::Error if no GL context can be
  /// made or a visual mesh cannot be read.
  SceneRenderer(const robot::Robot& robot, const terrain::Terrain& terrain, const RenderOptions& options);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  /// The trial as it was at simulated time t (base pose and joints interpolated between the two
  /// policy steps around t; contacts, targets and stage those of the step at or before t).
  terrain::RgbImage renderAt(const eval::TrialTrace& trace, double t);
  /// Frame `index` of frameCount(trace, options).
  terrain::RgbImage renderFrame(const eval::TrialTrace& trace, int index);

  const RenderOptions& options() const { return options_; }
  /// The robot's base colour (unlit), for tests that look for the robot in a frame.
  static terrain::Rgb baseColor();

 private:
  struct Impl;
  RenderOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gecco::render
