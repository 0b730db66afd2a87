#include "gecco/render/side_view.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "gecco/core/error.hpp"
#include "gecco/plan/gait.hpp"

namespace gecco::render {

terrain::Rgb footColor(const std::string& name) {
  try {
    const plan::FootRole r = plan::footRole(name);
    if (r.fore) return r.left ? terrain::Rgb{200, 0, 0} : terrain::Rgb{255, 140, 0};
    return r.left ? terrain::Rgb{0, 60, 220} : terrain::Rgb{0, 190, 220};
  } catch (const Error&) {
    return terrain::Rgb{255, 0, 255};
  }
}

void drawSideView(const eval::TrialTrace& tr, const terrain::Terrain& terrain, double leg_threshold,
                  const std::filesystem::path& path) {
  double x_lo = INFINITY, x_hi = -INFINITY;
  for (const auto& st : tr.steps) {
    x_lo = std::min(x_lo, st.p_WB.x());
    x_hi = std::max(x_hi, st.p_WB.x());
    for (const auto& f : st.feet) {
      x_lo = std::min(x_lo, f.p_W.x());
      x_hi = std::max(x_hi, f.p_W.x());
    }
  }
  terrain::ProfileOptions o;
  o.x_min = std::max(x_lo, -terrain.course.start_behind) - 0.4;
  o.x_max = x_hi + 0.6;
  o.pixels_per_metre = std::clamp(1600.0 / (o.x_max - o.x_min), 100.0, 400.0);
  o.title = fmt::format("{} {} {}: {} after {:.2f} s, {:.2f} m", tr.suite, tr.key.str(), tr.policy,
                        eval::outcomeName(tr.result.outcome), tr.result.time, tr.result.distance);
  terrain::ProfileCanvas c(terrain, o);
  const terrain::Rgb base{20, 20, 90}, black{0, 0, 0};
  const std::size_t nf = tr.foot_names.size();
  for (std::size_t i = 0; i < nf; ++i) {
    const terrain::Rgb col = footColor(tr.foot_names[i]);
    c.addNote(tr.foot_names[i] + ": path, touchdowns (dots), targets (rings)", col);
    Vec3 last_target = Vec3::Constant(NAN);
    for (std::size_t k = 1; k < tr.steps.size(); ++k) {
      const auto &a = tr.steps[k - 1].feet[i], &b = tr.steps[k].feet[i];
      c.drawLine(Vec2(a.p_W.x(), a.p_W.z()), Vec2(b.p_W.x(), b.p_W.z()), col, 1);
      if (b.contact && !a.contact) c.drawCircle(Vec2(b.p_W.x(), b.p_W.z()), 0.012, col, true);
      if (b.leg_force > leg_threshold) c.drawCircle(Vec2(b.p_W.x(), b.p_W.z() + 0.05), 0.006, black, true);
      if (b.target_W.allFinite() && !(b.target_W - last_target).isZero(1e-9)) {
        c.drawCircle(Vec2(b.target_W.x(), b.target_W.z()), 0.02, col, false);
        last_target = b.target_W;
      }
    }
  }
  for (std::size_t k = 1; k < tr.steps.size(); ++k)
    c.drawLine(Vec2(tr.steps[k - 1].p_WB.x(), tr.steps[k - 1].p_WB.z()),
               Vec2(tr.steps[k].p_WB.x(), tr.steps[k].p_WB.z()), base, 2);
  c.addNote("base: path; black dots 5 cm over a foot: its leg touches the terrain", base);
  if (!tr.steps.empty()) c.drawCircle(Vec2(tr.steps.back().p_WB.x(), tr.steps.back().p_WB.z()), 0.02, base, true);
  c.writePng(path);
}

}  // namespace gecco::render
