#pragma once
// Named, parameterised terrains: a terrain file (terrains/<name>.yaml) is parsed and validated once
// into a TerrainSpec; generate(spec, key) then builds one trial's Terrain from it with every random
// draw taken from Rng::forKey(key, "terrain"), so the same key gives the same geometry bit for bit.
//
// Course layout shared by every generator (x along the course, the robot starts at x = 0):
//   [-start_behind, feature_start)        start platform, top z = 0
//   [feature_start, feature_end)          the terrain's features (stairs, stones, beam, ...)
//   [feature_end, feature_end + end_length) end platform
//   a pit floor under everything, pit_depth below the lowest walkable top.
#include <filesystem>
#include <string>
#include <vector>

#include "gecco/core/rng.hpp"
#include "gecco/terrain/geometry.hpp"
#include "gecco/terrain/surface_map.hpp"

namespace gecco::terrain {

enum class Generator { Flat, Slope, Stairs, SteppingStones, Beam, Rough, RandomBoxes };
const char* generatorName(Generator g);

struct CourseParams {
  double goal_distance = 5.0;   ///< success distance along +x, m
  double start_length = 2.0;    ///< start platform length, m
  double start_behind = 1.2;    ///< part of the start platform behind x = 0, m
  double feature_length = 5.0;  ///< length of the feature section, m (a generator may round it up)
  double end_length = 1.5;      ///< end platform length, m
  double half_width = 1.0;      ///< half width of platforms and features, m
  double pit_depth = 1.0;       ///< pit floor depth below the lowest walkable top, m
};

struct SlopeParams {
  double angle = 0.0;  ///< rad, > 0
  bool up = true;
};

struct StairsParams {
  enum class Direction { Up, Down, Pyramid } direction = Direction::Up;
  double tread = 0.25;
  double riser = 0.20;
  int num_steps = 0;        ///< 0: fill the feature section (Up/Down); per side for Pyramid
  double top_length = 0.0;  ///< Pyramid: length of the top landing
};

struct SteppingStonesParams {
  double stone_length = 0.35;  ///< along x
  double stone_width = 0.35;   ///< along y
  double gap = 0.20;           ///< between stones along x (and to the platforms)
  double gap_y = 0.20;         ///< between columns
  int columns = 3;             ///< odd: one column is centred on the course line
  double height_range = 0.0;   ///< stone tops uniform in [-height_range/2, +height_range/2]
  double jitter = 0.0;         ///< stone centres shifted uniform in [-jitter, jitter] in x and y
};

struct BeamParams {
  double width = 0.30;
  double height = 0.0;  ///< beam top relative to the platforms
};

struct RoughParams {
  double spacing = 0.1;       ///< heightfield sample spacing, m
  double noise_min = 0.02;    ///< IsaacLab HfRandomUniform noise_range and noise_step
  double noise_max = 0.10;
  double noise_step = 0.02;
  int border_samples = 1;     ///< rows of samples at height 0 around the field (meets the platforms)
};

struct RandomBoxesParams {
  double grid_width = 0.45;    ///< IsaacLab MeshRandomGrid cell size
  double height = 0.10;        ///< cell tops uniform in [-height, +height]
};

/// Limits a terrain file may not exceed, so that a typo'd spacing is refused when the file is read and
/// not met as an out-of-memory kill mid-run. Every live environment (threads x batch: 32 on 2 cores
/// with batch 16) builds its own terrain.
/// - heightfield samples: 24 B each (the Geometry's heights, Bullet's copy, the SurfaceMap's), so
///   24 MB per terrain and 0.8 GB for 32 environments at the limit: 1000 x 1000 samples, e.g. 0.1 m
///   over 100 m x 100 m; the shipped rough course has 2,400.
/// - boxes: about 1 KB each (a Bullet body and shape, the Box, its SurfaceMap entry), so 20 MB per
///   terrain and 0.6 GB for 32 environments at the limit; shipped terrains have at most about 100.
inline constexpr double kMaxHeightfieldSamples = 1e6;
inline constexpr double kMaxTerrainBoxes = 2e4;

struct TerrainSpec {
  std::string name;           ///< the file's stem
  std::string file;           ///< where it was read from (for messages)
  std::string description;
  Generator generator = Generator::Flat;
  CourseParams course;
  SlopeParams slope;
  StairsParams stairs;
  SteppingStonesParams stones;
  BeamParams beam;
  RoughParams rough;
  RandomBoxesParams boxes;
};

/// One trial's terrain. Cheap to build (tens of microseconds for box terrains) and to copy.
struct Terrain {
  std::string name;
  Geometry geometry;
  Course course;
  SurfaceMap surface;
};

/// Names of the shipped terrains (terrains/*.yaml stems), sorted.
std::vector<std::string> terrainNames();

// A terrain given as text, wherever it is given (a suite's `terrains:`, `--terrain` of run, trace
// and robustness, the terrain commands, run.json, report-time identities), is read by one rule:
//  - text with a '/' or an extension ("my.yml", "../t/x.yaml") is a FILE, found beside
//    `relative_to` (a suite's folder) when given, then as given (the working folder), then in the
//    project root; its terrain is named by the file's stem ("my");
//  - anything else is the NAME of a shipped terrain, terrains/<name>.yaml (through findProjectFile).

/// Whether `name_or_path` is a file by the rule above.
bool isTerrainFile(const std::string& name_or_path);
/// The terrain's name: the text itself for a name, the file's stem for a file.
std::string terrainName(const std::string& name_or_path);
/// The file `name_or_path` stands for. Throws gecco::Error with the one message for each miss: a
/// name, "unknown terrain 'x' (did you mean 'y'?) (no terrains/x.yaml; known: ...)"; a file,
/// "terrain file 'x' not found (looked in ...)". Callers prefix where it was given.
std::filesystem::path findTerrainFile(const std::string& name_or_path, const std::filesystem::path& relative_to = {});

/// The spec of a terrain named or found by findTerrainFile (no `relative_to`). Unknown names and
/// invalid files throw gecco::Error / ConfigError naming file and key.
TerrainSpec loadTerrainSpec(const std::string& name_or_path);
/// Parses and validates terrain YAML text; `name` is the terrain name and `file` the file named
/// in errors.
TerrainSpec parseTerrainSpec(const std::string& yaml_text, const std::string& name, const std::string& file);
/// Builds the geometry of one trial. Deterministic in (spec, key).
Terrain generate(const TerrainSpec& spec, const TrialKey& key);
/// Geometry and course only (no SurfaceMap), for callers that index it themselves.
void generateGeometry(const TerrainSpec& spec, const TrialKey& key, Geometry& geometry, Course& course);

}  // namespace gecco::terrain
