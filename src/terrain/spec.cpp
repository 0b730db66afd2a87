// Terrain files: parsing, validation and the registry of named terrains.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "gecco/core/config.hpp"
#include "gecco/core/error.hpp"
#include "gecco/core/fs_query.hpp"
#include "gecco/core/paths.hpp"
#include "gecco/core/suggest.hpp"
#include "gecco/terrain/terrain.hpp"

namespace gecco::terrain {

const char* generatorName(Generator g) {
  switch (g) {
    case Generator::Flat: return "flat";
    case Generator::Slope: return "slope";
    case Generator::Stairs: return "stairs";
    case Generator::SteppingStones: return "stepping_stones";
    case Generator::Beam: return "beam";
    case Generator::Rough: return "rough";
    case Generator::RandomBoxes: return "random_boxes";
  }
  return "unknown";
}

namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// A length that must be strictly positive: zero-sized boxes make degenerate Bullet shapes.
double positive(const ConfigNode& n, const char* key, std::optional<double> def = std::nullopt,
                double max = 1e3) {
  const auto c = n.find(key);
  if (!c) {
    if (def) return *def;
    n.at(key);  // throws "required key is missing" naming the key
  }
  const double v = c->asDouble();
  if (!(v > 0.0)) c->fail("must be a positive length in metres, got " + num(v));
  if (v > max) c->fail("must be at most " + num(max) + ", got " + num(v));
  return v;
}

double nonNegative(const ConfigNode& n, const char* key, double def, double max = 1e3) {
  const auto c = n.find(key);
  if (!c) return def;
  const double v = c->asDouble();
  if (v < 0.0) c->fail("must not be negative, got " + num(v));
  if (v > max) c->fail("must be at most " + num(max) + ", got " + num(v));
  return v;
}

void parseCourse(const ConfigNode& root, CourseParams& c) {
  const auto n = root.find("course");
  if (!n) return;
  n->allowKeys({"goal_distance", "start_length", "start_behind", "feature_length", "end_length",
                "half_width", "pit_depth"});
  c.goal_distance = positive(*n, "goal_distance", c.goal_distance);
  c.start_length = positive(*n, "start_length", c.start_length);
  c.start_behind = positive(*n, "start_behind", c.start_behind);
  c.feature_length = positive(*n, "feature_length", c.feature_length);
  c.end_length = nonNegative(*n, "end_length", c.end_length);
  c.half_width = positive(*n, "half_width", c.half_width);
  c.pit_depth = positive(*n, "pit_depth", c.pit_depth, 20.0);
  if (c.start_behind >= c.start_length) {
    n->at("start_behind").fail("must be shorter than course.start_length (" + num(c.start_length) +
                               "): the robot starts at x = 0 on the start platform");
  }
}

// Refuses a terrain above kMaxHeightfieldSamples or kMaxTerrainBoxes at the key that sets its
// resolution. The counts follow generate.cpp's layout, in doubles so that nothing overflows first.
void checkSize(const ConfigNode& root, const TerrainSpec& s) {
  const CourseParams& c = s.course;
  auto at = [&](const char* section, const char* key) {
    return root.has(section) && root.at(section).has(key) ? root.at(section).at(key)
                                                        : root.has(section) ? root.at(section) : root;
  };
  auto tooMany = [](double n, double limit, const std::string& what, const std::string& how) {
    char buf[320];
    std::snprintf(buf, sizeof buf, "this terrain would need %.4g %s; the limit is %.4g (memory: see terrain.hpp): %s",
                  n, what.c_str(), limit, how.c_str());
    return std::string(buf);
  };
  const double width = 2.0 * c.half_width;
  switch (s.generator) {
    case Generator::Rough: {
      const double n = (c.feature_length / s.rough.spacing + 2.0) * (width / s.rough.spacing + 2.0);
      if (n > kMaxHeightfieldSamples)
        at("rough", "spacing").fail(tooMany(n, kMaxHeightfieldSamples, "heightfield samples",
                                            "use a coarser rough.spacing or a smaller course"));
      break;
    }
    case Generator::Stairs: {
      const double steps = s.stairs.num_steps > 0 ? s.stairs.num_steps : std::ceil(c.feature_length / s.stairs.tread);
      const double boxes = s.stairs.direction == StairsParams::Direction::Pyramid ? 2.0 * steps : steps;
      if (boxes > kMaxTerrainBoxes)
        at("stairs", "tread").fail(tooMany(boxes, kMaxTerrainBoxes, "boxes (steps)", "use a longer stairs.tread"));
      break;
    }
    case Generator::SteppingStones: {
      const auto& p = s.stones;
      const double n = std::ceil(c.feature_length / (p.stone_length + p.gap)) * p.columns;
      if (n > kMaxTerrainBoxes)
        at("stepping_stones", "stone_length")
            .fail(tooMany(n, kMaxTerrainBoxes, "boxes (stones)", "use longer stones or wider gaps"));
      break;
    }
    case Generator::RandomBoxes: {
      const double w = s.boxes.grid_width;
      const double n = std::ceil(c.feature_length / w) * std::ceil(width / w);
      if (n > kMaxTerrainBoxes)
        at("random_boxes", "grid_width").fail(tooMany(n, kMaxTerrainBoxes, "boxes", "use a larger random_boxes.grid_width"));
      break;
    }
    default: break;
  }
}

}  // namespace

TerrainSpec parseTerrainSpec(const std::string& yaml_text, const std::string& name, const std::string& file) {
  const ConfigNode root = ConfigNode::loadString(yaml_text, file);
  if (!root.isMap()) root.fail("a terrain file must be a map with at least 'generator'");
  root.allowKeys({"description", "generator", "course", "slope", "stairs", "stepping_stones", "beam",
                  "rough", "random_boxes"});
  TerrainSpec s;
  s.name = name;
  s.file = file;
  s.description = root.getString("description", std::string());
  const std::string g = root.getEnum(
      "generator", {"flat", "slope", "stairs", "stepping_stones", "beam", "rough", "random_boxes"});
  // Only the generator's own section may appear: a stray section is a typo, not a silent no-op.
  for (const char* sec : {"slope", "stairs", "stepping_stones", "beam", "rough", "random_boxes"}) {
    if (root.has(sec) && g != sec) {
      root.at(sec).fail(std::string("section '") + sec + "' does not apply to generator '" + g + "'");
    }
  }
  parseCourse(root, s.course);
  CourseParams& c = s.course;

  if (g == "flat") {
    s.generator = Generator::Flat;
  } else if (g == "slope") {
    s.generator = Generator::Slope;
    const ConfigNode n = root.at("slope");
    n.allowKeys({"angle_deg", "direction"});
    const double deg = positive(n, "angle_deg", std::nullopt, 45.0);
    s.slope.angle = deg * M_PI / 180.0;
    s.slope.up = n.getEnum("direction", {"up", "down"}) == "up";
  } else if (g == "stairs") {
    s.generator = Generator::Stairs;
    const ConfigNode n = root.at("stairs");
    n.allowKeys({"direction", "tread", "riser", "num_steps", "top_length"});
    const std::string d = n.getEnum("direction", {"up", "down", "pyramid"});
    s.stairs.direction = d == "up"     ? StairsParams::Direction::Up
                         : d == "down" ? StairsParams::Direction::Down
                                       : StairsParams::Direction::Pyramid;
    s.stairs.tread = positive(n, "tread", std::nullopt, 5.0);
    s.stairs.riser = positive(n, "riser", std::nullopt, 1.0);
    s.stairs.num_steps = static_cast<int>(n.getInt("num_steps", 0, 0, 1000));
    if (s.stairs.direction == StairsParams::Direction::Pyramid) {
      s.stairs.top_length = positive(n, "top_length");
      if (s.stairs.num_steps == 0) n.at("num_steps").fail("a pyramid needs num_steps >= 1");
    } else if (n.has("top_length")) {
      n.at("top_length").fail("only a pyramid staircase has a top landing");
    }
  } else if (g == "stepping_stones") {
    s.generator = Generator::SteppingStones;
    const ConfigNode n = root.at("stepping_stones");
    n.allowKeys({"stone_length", "stone_width", "gap", "gap_y", "columns", "height_range", "jitter"});
    auto& p = s.stones;
    p.stone_length = positive(n, "stone_length", std::nullopt, 5.0);
    p.stone_width = positive(n, "stone_width", std::nullopt, 5.0);
    p.gap = nonNegative(n, "gap", -1.0);
    if (p.gap < 0.0) n.at("gap");  // required: throws naming the key
    p.gap_y = nonNegative(n, "gap_y", p.gap);
    p.columns = static_cast<int>(n.getInt("columns", 3, 1, 99));
    if (p.columns % 2 == 0) n.at("columns").fail("must be odd, so that one column lies on the course line");
    p.height_range = nonNegative(n, "height_range", 0.0, 1.0);
    p.jitter = nonNegative(n, "jitter", 0.0, 1.0);
    if (p.jitter > 0.0 && !(2.0 * p.jitter < std::min(p.gap, p.gap_y))) {
      n.at("jitter").fail("must be less than half of the smaller gap (" + num(std::min(p.gap, p.gap_y)) +
                          "), or stones could touch or overlap");
    }
    // The course must hold at least two rows of stones (each preceded by a gap) before the end platform.
    const double need = 2.0 * (p.stone_length + p.gap) + p.gap;
    if (need > c.feature_length) {
      const double max_gap = (c.feature_length - 2.0 * p.stone_length) / 3.0;
      n.at("gap").fail("gap " + num(p.gap) + " m is wider than the course allows: two rows of " +
                       num(p.stone_length) + " m stones need " + num(need) + " m but course.feature_length is " +
                       num(c.feature_length) + " m (largest gap: " + num(std::max(0.0, max_gap)) + " m)");
    }
    // Platforms as wide as the stone grid unless the file says otherwise.
    const bool hw_given = root.has("course") && root.at("course").has("half_width");
    const double grid_half = 0.5 * (p.columns * p.stone_width + (p.columns - 1) * p.gap_y);
    if (!hw_given) c.half_width = grid_half;
  } else if (g == "beam") {
    s.generator = Generator::Beam;
    const ConfigNode n = root.at("beam");
    n.allowKeys({"width", "height"});
    s.beam.width = positive(n, "width", std::nullopt, 10.0);
    s.beam.height = n.getDouble("height", 0.0, -1.0, 1.0);
    if (s.beam.width > 2.0 * c.half_width) {
      n.at("width").fail("beam width " + num(s.beam.width) + " is wider than the course (2 * course.half_width = " +
                         num(2.0 * c.half_width) + ")");
    }
  } else if (g == "rough") {
    s.generator = Generator::Rough;
    if (const auto n = root.find("rough")) {
      n->allowKeys({"spacing", "noise_min", "noise_max", "noise_step", "border_samples"});
      auto& r = s.rough;
      r.spacing = positive(*n, "spacing", r.spacing, 1.0);
      r.noise_min = nonNegative(*n, "noise_min", r.noise_min, 1.0);
      r.noise_max = nonNegative(*n, "noise_max", r.noise_max, 1.0);
      r.noise_step = positive(*n, "noise_step", r.noise_step, 1.0);
      r.border_samples = static_cast<int>(n->getInt("border_samples", r.border_samples, 0, 100));
      if (r.noise_max < r.noise_min) n->at("noise_max").fail("must be >= rough.noise_min (" + num(r.noise_min) + ")");
    }
  } else if (g == "random_boxes") {
    s.generator = Generator::RandomBoxes;
    const ConfigNode n = root.at("random_boxes");
    n.allowKeys({"grid_width", "height"});
    s.boxes.grid_width = positive(n, "grid_width", std::nullopt, 5.0);
    s.boxes.height = nonNegative(n, "height", 0.1, 1.0);
  }

  checkSize(root, s);

  // At least the goal plus a margin: a robot that reaches the goal must still have ground under it.
  // Measured on the geometry the generator builds, not on feature_length: a flight of num_steps
  // risers, a heightfield's whole samples and a grid of whole stones or boxes end where they end.
  // Every trial of a spec has the same extent along the course (the key moves heights and stones
  // within their cells only), so one build with any key is the measure.
  constexpr double kGoalMargin = 0.5;
  Geometry built;
  Course course;
  generateGeometry(s, TrialKey{0, name, 0, 0}, built, course);
  const double end_x = course.length;
  if (end_x < c.goal_distance + kGoalMargin) {
    const bool flight = s.generator == Generator::Stairs && s.stairs.num_steps > 0;
    const ConfigNode at = flight ? root.at("stairs").at("num_steps") : root.has("course") ? root.at("course") : root;
    at.fail("the course ends " + num(end_x) + " m past the start (its feature section " + num(course.feature_start) +
            " to " + num(course.feature_end) + " m as built, then end_length " + num(c.end_length) +
            " m), short of goal_distance " + num(c.goal_distance) + " m + " + num(kGoalMargin) + " m margin; " +
            (flight ? "more num_steps, a longer tread or a longer course.end_length"
                    : "lengthen course.feature_length or course.end_length"));
  }
  return s;
}

std::vector<std::string> terrainNames() {
  std::vector<std::string> out;
  const auto dir = findProjectFile("terrains");
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) return out;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    if (e.is_regular_file() && e.path().extension() == ".yaml") out.push_back(e.path().stem().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

bool isTerrainFile(const std::string& name_or_path) {
  return name_or_path.find('/') != std::string::npos || std::filesystem::path(name_or_path).has_extension();
}

std::string terrainName(const std::string& name_or_path) {
  return isTerrainFile(name_or_path) ? std::filesystem::path(name_or_path).stem().string() : name_or_path;
}

std::filesystem::path findTerrainFile(const std::string& name_or_path, const std::filesystem::path& relative_to) {
  namespace fs = std::filesystem;
  if (isTerrainFile(name_or_path)) {
    const fs::path p(name_or_path);
    if (!relative_to.empty() && p.is_relative() && pathExists(relative_to / p)) return relative_to / p;
    const fs::path found = findProjectFile(p);
    if (pathExists(found)) return found;
    const std::string first = relative_to.empty() ? std::string("the working folder") : relative_to.string();
    throw Error("terrain file '" + name_or_path + "' not found (looked in " + first + " and " + projectRoot().string() +
                ")");
  }
  const fs::path named = findProjectFile(fs::path("terrains") / (name_or_path + ".yaml"));
  if (!pathExists(named)) {
    const std::vector<std::string> names = terrainNames();
    std::string known;
    for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
    throw Error("unknown terrain '" + name_or_path + "'" + didYouMean(name_or_path, names) + " (no terrains/" +
                name_or_path + ".yaml; known: " + (known.empty() ? "none" : known) + ")");
  }
  return named;
}

TerrainSpec loadTerrainSpec(const std::string& name_or_path) {
  const std::filesystem::path file = findTerrainFile(name_or_path);
  return parseTerrainSpec(readTextFile(file), terrainName(name_or_path), file.string());
}

}  // namespace gecco::terrain
