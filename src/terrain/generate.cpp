// Terrain generators: one trial's geometry from a validated spec and the trial's key.
//
// Every solid is a box reaching down to the pit floor, so that from the side a course looks like
// columns standing in a pit, and no surface floats. The draw order of random numbers is fixed
// (rows, then columns, then x, y, z per stone), which is what makes a key reproduce bit for bit.
#include <algorithm>
#include <cmath>

#include "gecco/core/rng.hpp"
#include "gecco/terrain/terrain.hpp"

namespace gecco::terrain {

namespace {

// An axis-aligned column (xy footprint and a top); its bottom is set once the pit floor is known.
struct Column {
  double x0, x1, y0, y1, top;
  SurfaceKind kind;
};

struct Builder {
  std::vector<Column> columns;
  std::vector<Box> tilted;       // slopes: kept as given
  double min_walkable = 0.0;     // lowest walkable top (the start platform is at 0)
  double min_x = 0.0, max_x = 0.0, half_y = 0.0;

  void column(double x0, double x1, double y0, double y1, double top, SurfaceKind kind) {
    columns.push_back({x0, x1, y0, y1, top, kind});
    min_walkable = std::min(min_walkable, top);
  }
};

void finish(Builder& b, const CourseParams& c, double feature_start, double feature_end, double end_top,
            Geometry& g, Course& course) {
  const double hw = c.half_width;
  // Start and end platforms.
  b.column(-c.start_behind, feature_start, -hw, hw, 0.0, SurfaceKind::Platform);
  if (c.end_length > 0.0) b.column(feature_end, feature_end + c.end_length, -hw, hw, end_top, SurfaceKind::Platform);
  b.min_walkable = std::min(b.min_walkable, end_top);

  const double floor_z = b.min_walkable - c.pit_depth;
  constexpr double kFloorThickness = 0.2;
  constexpr double kFloorMargin = 1.0;  // pit floor beyond the course, so a fall lands on something
  g.boxes.reserve(b.columns.size() + b.tilted.size() + 1);
  for (const Column& col : b.columns) {
    Box box;
    box.center = Vec3(0.5 * (col.x0 + col.x1), 0.5 * (col.y0 + col.y1), 0.5 * (col.top + floor_z));
    box.half_extents = Vec3(0.5 * (col.x1 - col.x0), 0.5 * (col.y1 - col.y0), 0.5 * (col.top - floor_z));
    box.kind = col.kind;
    g.boxes.push_back(box);
  }
  for (const Box& t : b.tilted) g.boxes.push_back(t);
  const double x_lo = -c.start_behind - kFloorMargin;
  const double x_hi = feature_end + c.end_length + kFloorMargin;
  const double y_hi = std::max(hw, b.half_y) + kFloorMargin;
  Box floor;
  floor.center = Vec3(0.5 * (x_lo + x_hi), 0.0, floor_z - 0.5 * kFloorThickness);
  floor.half_extents = Vec3(0.5 * (x_hi - x_lo), y_hi, 0.5 * kFloorThickness);
  floor.kind = SurfaceKind::Pit;
  g.boxes.push_back(floor);

  course.start = Vec3::Zero();
  course.heading = 0.0;
  course.goal_distance = c.goal_distance;
  course.length = feature_end + c.end_length;
  course.half_width = hw;
  course.pit_depth = c.pit_depth;
  course.start_behind = c.start_behind;
  course.feature_start = feature_start;
  course.feature_end = feature_end;
  course.pit_floor_z = floor_z;
}

}  // namespace

void generateGeometry(const TerrainSpec& spec, const TrialKey& key, Geometry& g, Course& course) {
  g = Geometry{};
  const CourseParams& c = spec.course;
  const double x0 = c.start_length - c.start_behind;
  const double hw = c.half_width;
  Builder b;
  double x1 = x0 + c.feature_length;
  double end_top = 0.0;
  Rng rng = Rng::forKey(key, "terrain");

  switch (spec.generator) {
    case Generator::Flat:
      // One continuous ground: the feature section at the platforms' height.
      b.column(x0, x1, -hw, hw, 0.0, SurfaceKind::Ground);
      break;

    case Generator::Slope: {
      // A tilted box: its top is an exact plane with exact edges, meets both platforms on a shared
      // edge at the same height, and costs Bullet one box contact instead of a heightfield's
      // triangles (bullet_pitfalls.md #8).
      const double th = spec.slope.angle;
      const double rise = c.feature_length * std::tan(th) * (spec.slope.up ? 1.0 : -1.0);
      const double thick = 0.3;
      const double len = c.feature_length / std::cos(th);
      Box r;
      r.kind = SurfaceKind::Slope;
      r.pitch = spec.slope.up ? -th : th;
      r.half_extents = Vec3(0.5 * len, hw, 0.5 * thick);
      const Vec3 n = r.orientation() * Vec3::UnitZ();
      const Vec3 mid_top(x0 + 0.5 * c.feature_length, 0.0, 0.5 * rise);
      r.center = mid_top - 0.5 * thick * n;
      b.tilted.push_back(r);
      end_top = rise;
      b.min_walkable = std::min(b.min_walkable, rise);
      break;
    }

    case Generator::Stairs: {
      const auto& s = spec.stairs;
      using D = StairsParams::Direction;
      const int n = s.num_steps > 0 ? s.num_steps
                                    : static_cast<int>(std::ceil(c.feature_length / s.tread - 1e-9));
      double x = x0;
      const double sign = s.direction == D::Down ? -1.0 : 1.0;
      for (int k = 1; k <= n; ++k, x += s.tread) {
        b.column(x, x + s.tread, -hw, hw, sign * k * s.riser, SurfaceKind::Stair);
      }
      end_top = sign * n * s.riser;
      if (s.direction == D::Pyramid) {
        b.column(x, x + s.top_length, -hw, hw, n * s.riser, SurfaceKind::Platform);
        x += s.top_length;
        for (int k = n - 1; k >= 1; --k, x += s.tread) {
          b.column(x, x + s.tread, -hw, hw, k * s.riser, SurfaceKind::Stair);
        }
        end_top = 0.0;
      }
      x1 = x;
      break;
    }

    case Generator::SteppingStones: {
      const auto& p = spec.stones;
      const double pitch = p.stone_length + p.gap;
      const int rows = static_cast<int>(std::ceil((c.feature_length - p.gap) / pitch - 1e-9));
      const int m = (p.columns - 1) / 2;
      const double pitch_y = p.stone_width + p.gap_y;
      for (int r = 0; r < rows; ++r) {
        const double cx = x0 + p.gap + 0.5 * p.stone_length + r * pitch;
        for (int col = -m; col <= m; ++col) {
          const double cy = col * pitch_y;
          // Draw all three every time, even when a range is zero, so that streams stay aligned.
          const double dx = rng.uniform(-p.jitter, p.jitter);
          const double dy = rng.uniform(-p.jitter, p.jitter);
          const double top = rng.uniform(-0.5 * p.height_range, 0.5 * p.height_range);
          b.column(cx + dx - 0.5 * p.stone_length, cx + dx + 0.5 * p.stone_length, cy + dy - 0.5 * p.stone_width,
                   cy + dy + 0.5 * p.stone_width, top, SurfaceKind::Stone);
        }
      }
      x1 = x0 + rows * pitch + p.gap;
      b.half_y = m * pitch_y + 0.5 * p.stone_width + p.jitter;
      break;
    }

    case Generator::Beam:
      b.column(x0, x1, -0.5 * spec.beam.width, 0.5 * spec.beam.width, spec.beam.height, SurfaceKind::Beam);
      break;

    case Generator::Rough: {
      const auto& r = spec.rough;
      HeightField hf;
      hf.kind = SurfaceKind::Rough;
      hf.spacing = r.spacing;
      hf.nx = std::max(2, static_cast<int>(std::lround(c.feature_length / r.spacing)) + 1);
      hf.ny = std::max(2, static_cast<int>(std::lround(2.0 * hw / r.spacing)) + 1);
      hf.origin = Vec2(x0, -0.5 * (hf.ny - 1) * r.spacing);
      hf.heights.assign(static_cast<std::size_t>(hf.nx) * hf.ny, 0.0);
      // IsaacLab's HfRandomUniform: heights uniform over {min, min + step, ..., <= max}, one per
      // sample, positive only; the border rows stay at 0 to meet the platforms without a step.
      const int levels = static_cast<int>(std::floor((r.noise_max - r.noise_min) / r.noise_step + 1e-9));
      for (int iy = 0; iy < hf.ny; ++iy) {
        for (int ix = 0; ix < hf.nx; ++ix) {
          const bool border = ix < r.border_samples || iy < r.border_samples || ix >= hf.nx - r.border_samples ||
                              iy >= hf.ny - r.border_samples;
          const std::int64_t k = rng.uniformInt(0, levels);  // drawn for border samples too: aligned streams
          hf.heights[static_cast<std::size_t>(iy) * hf.nx + ix] = border ? 0.0 : r.noise_min + k * r.noise_step;
        }
      }
      x1 = x0 + (hf.nx - 1) * r.spacing;
      b.half_y = 0.5 * (hf.ny - 1) * r.spacing;
      g.heightfields.push_back(std::move(hf));
      break;
    }

    case Generator::RandomBoxes: {
      const double w = spec.boxes.grid_width;
      const int nx = static_cast<int>(std::ceil(c.feature_length / w - 1e-9));
      const int ny = static_cast<int>(std::ceil(2.0 * hw / w - 1e-9));
      const double y_lo = -0.5 * ny * w;
      for (int ix = 0; ix < nx; ++ix) {
        for (int iy = 0; iy < ny; ++iy) {
          const double top = rng.uniform(-spec.boxes.height, spec.boxes.height);
          b.column(x0 + ix * w, x0 + (ix + 1) * w, y_lo + iy * w, y_lo + (iy + 1) * w, top, SurfaceKind::Ground);
        }
      }
      x1 = x0 + nx * w;
      b.half_y = 0.5 * ny * w;
      break;
    }
  }
  finish(b, c, x0, x1, end_top, g, course);
}

Terrain generate(const TerrainSpec& spec, const TrialKey& key) {
  Terrain t;
  t.name = spec.name;
  generateGeometry(spec, key, t.geometry, t.course);
  t.surface = SurfaceMap(t.geometry);
  return t;
}

}  // namespace gecco::terrain
