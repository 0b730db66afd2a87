#pragma once
// The trial from the side (`trace --png` and the report's failure gallery): the terrain's cut along
// the course, the base's path, each foot's path with its touchdowns and targets, and where a leg
// other than its foot touched.
#include <filesystem>
#include <string>

#include "gecco/eval/trace.hpp"
#include "gecco/terrain/preview.hpp"
#include "gecco/terrain/terrain.hpp"

namespace gecco::render {

/// One colour per foot for every drawing (plan footholds, side views, videos), so that a foot looks
/// the same in all: fore feet warm, hind feet cool; left darker, right lighter; an unknown name magenta.
terrain::Rgb footColor(const std::string& foot_name);

/// Draws the side view of `trace` on `terrain` into `png`; `leg_threshold` is the robot's
/// foot_contact_threshold (N). Throws gecco::Error naming the file when it cannot be written.
void drawSideView(const eval::TrialTrace& trace, const terrain::Terrain& terrain, double leg_threshold,
                  const std::filesystem::path& png);

}  // namespace gecco::render
