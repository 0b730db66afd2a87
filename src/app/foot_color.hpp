#pragma once
// One colour per foot for every drawing the commands make (plan footholds, trial side views), so
// that a foot looks the same in both.
#include <string>

#include "gecco/core/error.hpp"
#include "gecco/plan/gait.hpp"
#include "gecco/terrain/preview.hpp"

namespace gecco::app {

/// Feet by leg: fore feet warm, hind feet cool; left darker, right lighter; an unknown name magenta.
inline terrain::Rgb footColor(const std::string& name) {
  try {
    const plan::FootRole r = plan::footRole(name);
    if (r.fore) return r.left ? terrain::Rgb{200, 0, 0} : terrain::Rgb{255, 140, 0};
    return r.left ? terrain::Rgb{0, 60, 220} : terrain::Rgb{0, 190, 220};
  } catch (const Error&) {
    return terrain::Rgb{255, 0, 255};
  }
}

}  // namespace gecco::app
