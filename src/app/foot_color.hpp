#pragma once
// The commands' foot colours are the render module's, so a foot looks the same in a plan drawing,
// a trial's side view and its video.
#include "gecco/render/side_view.hpp"

namespace gecco::app {

using render::footColor;

}  // namespace gecco::app
